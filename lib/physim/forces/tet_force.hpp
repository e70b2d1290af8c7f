#pragma once
/// Linear tetrahedral finite elements (Sifakis & Barbic, "FEM simulation of 3D
/// deformable solids", SIGGRAPH 2012 course, chapter 4). Element e with
/// vertices x_0..x_3, rest inverse B = Dm^-1 and rest volume V has
///   F = Ds B = sum_a x_a b_a^T,   Ds = [x_1 - x_0, x_2 - x_0, x_3 - x_0],
/// with b_a the rows of B for a = 1..3 and b_0 = -(b_1 + b_2 + b_3), so that
/// a translation leaves F unchanged. Energy U = V Psi(F) (tet_materials.hpp);
/// forces f_a = -dU/dx_a = -V P(F) b_a; stiffness
///   d f_a / d x_b = -V sum_jl (dP/dF)_(i j),(k l) b_a[j] b_b[l]   (block (i, k)).
/// For implicit_euler the 9 x 9 dP/dF is first projected onto the positive
/// semidefinite cone (its negative eigenvalues set to 0; Teran et al. 2005
/// do it in the diagonal frame), so every element's block is negative
/// semidefinite, as conjugate gradients needs. Where dP/dF is already definite
/// (at rest, stretched elements) the projection changes nothing; the corotated
/// model's twist modes, 2 mu (1 - 2 / (s_i + s_j)) + ..., are indefinite under
/// compression (s_i + s_j < 2), and there the Jacobian is the projected one.
///
/// Damping: Kelvin-Voigt viscosity with the linear material's moduli,
///   P_v = beta (2 mu sym(dF/dt) + lambda tr(dF/dt) I),   dF/dt = sum_a v_a b_a^T,
/// i.e. stiffness-proportional Rayleigh damping (beta K_0) of the linearised
/// element: a mode of frequency omega decays at the rate beta omega^2 / 2.
/// Linear in v, so its Jacobian is exact and constant; it dissipates
/// V beta (2 mu |sym Fdot|^2 + lambda (tr Fdot)^2) >= 0 (nu > -1). A rigid
/// rotation of the undeformed solid has sym(dF/dt) = 0: it is not damped.
///
/// Serial loops in element order: the sums do not depend on the thread count.
#include <vector>

#include "physim/core/sparse.hpp"
#include "physim/core/types.hpp"
#include "physim/model/tet_set.hpp"

namespace physim::forces {

/// F of element e at positions x (3 x N).
Eigen::Matrix3d deformation_gradient(const TetSet& tets, Index e, const Eigen::Ref<const Matrix3Xd>& x);

/// Adds the elastic forces of every element to f (3 x N).
void accumulate_tet_elasticity(const TetSet& tets, const Eigen::Ref<const Matrix3Xd>& x, Matrix3Xd& f);
/// sum_e V_e Psi(F_e) [J].
double tet_elastic_energy(const TetSet& tets, const Eigen::Ref<const Matrix3Xd>& x);
/// The 12 x 12 stiffness d f / d x of element e (vertex a, component i at row 3 a + i);
/// `project`: dP/dF projected as above (negative semidefinite).
Eigen::Matrix<double, 12, 12> tet_stiffness(const TetSet& tets, Index e, const Eigen::Ref<const Matrix3Xd>& x,
                                            bool project);
/// Appends every element's projected stiffness to dfdx (144 triplets per element, element order).
void add_tet_elasticity_jacobian(const TetSet& tets, const Eigen::Ref<const Matrix3Xd>& x,
                                 std::vector<Triplet>& dfdx);

/// Adds the viscous forces at velocities v (3 x N) to f.
void accumulate_tet_damping(const TetSet& tets, const Eigen::Ref<const Matrix3Xd>& v, Matrix3Xd& f);
/// Appends d f / d v of the viscosity (elements with beta > 0).
void add_tet_damping_jacobian(const TetSet& tets, std::vector<Triplet>& dfdv);

}  // namespace physim::forces
