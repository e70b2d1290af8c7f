#pragma once
/// Bending of triangle meshes (cloth), per hinge: an interior edge p0-p1 with
/// the wings p2 (triangle p0, p1, p2) and p3 (triangle p1, p0, p3); model/model.hpp
/// HingeSet. Two energies of the same stiffness k [J = N m]:
///
/// Dihedral (discrete shells, Grinspun et al. 2003; forces as Bridson et al. 2003):
///   E = (k/2) w (theta - theta0)^2,   w = |e|^2 / (A0 + A1) at rest,
/// theta the signed angle between the triangles' normals, atan2((n2 x n1).e, n1.n2)
/// with unit normals n and edge direction e (0 when flat; positive when the
/// wings fold towards the side their normals point to). With N1 = (p2 - p0) x (p2 - p1),
/// N2 = (p3 - p1) x (p3 - p0), e = p1 - p0, the exact gradient of theta is
///   d theta/d p2 = |e| N1/|N1|^2,   d theta/d p3 = |e| N2/|N2|^2,
///   d theta/d p0 = (p2 - p1).e/|e| N1/|N1|^2 + (p3 - p1).e/|e| N2/|N2|^2,
///   d theta/d p1 = -(p2 - p0).e/|e| N1/|N1|^2 - (p3 - p0).e/|e| N2/|N2|^2,
/// which sum to zero (Bridson et al. 2003, section 4). No Jacobian: the kind
/// enters implicit_euler explicitly.
///
/// Isometric (Bergou et al. 2006, a quadratic energy for flat rest states):
///   E = (k / (2 (A0 + A1))) |C|^2,   C = sum_i K_i p_i,
/// K the cotangent weights at rest, K = (c_A1 + c_B1, c_A0 + c_B0, -(c_A0 + c_A1),
/// -(c_B0 + c_B1)), c_Tv the cotangent of triangle T's angle at p_v (A the
/// triangle of p2, B that of p3). sum K = 0 and C = 0 on a flat rest state (the
/// cotangent Laplacian's linear precision), so E is invariant to rigid motion
/// of a flat hinge; f_i = -(k / (A0 + A1)) K_i C and the Jacobian
/// -(k / (A0 + A1)) K_i K_j I3 is constant, exact and symmetric negative
/// semidefinite (what implicit_euler's conjugate gradients need).
///
/// The two agree for small angles about a flat rest: folding one wing by theta
/// about the edge gives |C| = 2 |e| sin(theta/2) (|K_3| = cot a + cot b = |e|/h3,
/// the wing moves by 2 h3 sin(theta/2)), so E_iso / E_dih = (2 sin(theta/2) / theta)^2
/// = 1 - theta^2/12 + O(theta^4).
///
/// The weight w = |e|^2/(A0 + A1) is a third of Grinspun's 3 |e|^2/(A0 + A1),
/// chosen so that k is the plate's bending stiffness D of E = (D/2) integral kappa^2 dA
/// on the cloth generator's grid (rectangular cells split along one diagonal):
/// a cylindrical bend of curvature kappa about either grid axis, or about the
/// cells' diagonals' direction, gives exactly that energy as kappa -> 0 (only
/// one family of edges folds, by kappa times their spacing); about the other
/// diagonal direction all three families fold and the sheet is 3 times stiffer
/// (the grid's one-way diagonals; tested in tests/forces/bending_force_test.cpp).
/// Hinges whose triangle has collapsed (|N| = 0) exert no force.
#include <array>
#include <vector>

#include "physim/core/sparse.hpp"
#include "physim/core/types.hpp"
#include "physim/model/model.hpp"

namespace physim::forces {

/// Rest quantities of the hinge p (p0, p1 the edge; p2, p3 the wings): fills
/// weight, area, rest_angle and cotangent. Precondition: neither triangle is degenerate.
struct HingeRest {
  double weight = 0.0;
  double area = 0.0;
  double rest_angle = 0.0;
  std::array<double, 4> cotangent{};
};
HingeRest hinge_rest(const std::array<Vec3, 4>& p);

/// The signed dihedral angle theta [rad] of the hinge and, when `gradient` is
/// not null, d theta/d p_i. Returns false (theta 0, gradient 0) when a triangle is degenerate.
bool dihedral_angle(const std::array<Vec3, 4>& p, double& theta, std::array<Vec3, 4>* gradient);

/// Appends a hinge to `hinges`: its particles, stiffness and rest
/// quantities from the positions x (3 x N).
void add_hinge(HingeSet& hinges, const std::array<int, 4>& particles, double stiffness,
               const Eigen::Ref<const Matrix3Xd>& x);

/// Adds the dihedral bending forces [N] to f (3 x N).
void accumulate_dihedral_bending(const HingeSet& hinges, const Eigen::Ref<const Matrix3Xd>& x, Matrix3Xd& f);
/// sum_k (k/2) w (theta - theta0)^2 [J].
double dihedral_bending_potential(const HingeSet& hinges, const Eigen::Ref<const Matrix3Xd>& x);

/// Adds the isometric bending forces [N] to f (3 x N).
void accumulate_isometric_bending(const HingeSet& hinges, const Eigen::Ref<const Matrix3Xd>& x, Matrix3Xd& f);
/// sum_k (k / (2 A)) |sum_i K_i p_i|^2 [J].
double isometric_bending_potential(const HingeSet& hinges, const Eigen::Ref<const Matrix3Xd>& x);
/// Appends df/dx [N/m] of the isometric forces as triplets over position
/// coordinates (row and column 3 i + c), duplicates meant to be summed.
void add_isometric_bending_jacobian(const HingeSet& hinges, std::vector<Triplet>& dfdx);

}  // namespace physim::forces
