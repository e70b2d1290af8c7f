#pragma once
/// Mass properties of the rigid-body shapes (Baraff, "Rigid Body Simulation",
/// SIGGRAPH 2001 course notes, section 2.9): volume, and the inertia tensor about
/// the centre of mass in the body frame, by closed form. The body frame has its
/// origin at the centre of mass and the shape's symmetry axes as its axes.
#include <string_view>

#include "physim/model/model.hpp"

namespace physim::rigid {

using Matrix3d = Eigen::Matrix3d;

using Shape = BodyShape;

/// "sphere", "box", "capsule", "cylinder".
std::string_view to_string(Shape shape);

/// Volume [m^3] of the solid shape.
double volume(const ShapeSize& shape);

/// Inertia tensor [kg m^2] of the solid shape of uniform density and mass `mass`,
/// about its centre of mass, in the body frame (diagonal: the frame is principal).
///  - sphere:   (2/5) m r^2 on each axis;
///  - box:      m/12 (b^2 + c^2, a^2 + c^2, a^2 + b^2);
///  - cylinder: I_zz = m r^2 / 2, I_xx = I_yy = m (3 r^2 + h^2) / 12;
///  - capsule:  cylinder part m_c = rho pi r^2 h and the two caps (a sphere)
///    m_s = rho 4/3 pi r^3: I_zz = m_c r^2/2 + (2/5) m_s r^2,
///    I_xx = m_c (h^2/12 + r^2/4) + m_s (2 r^2/5 + h^2/4 + 3 h r/8)
///    (each cap about its own centre of mass, 3r/8 from its flat face, then
///    moved h/2 + 3r/8 by the parallel-axis theorem).
Matrix3d inertia(const ShapeSize& shape, double mass);

/// The parallel-axis theorem: the inertia about a point at `offset` [m] from the
/// centre of mass, I = I_com + m (|d|^2 E - d d^T).
Matrix3d parallel_axis(const Matrix3d& inertia_com, double mass, const Vec3& offset);

/// Why `inertia` cannot be a rigid body's inertia tensor, or empty when it can:
/// it must be symmetric (within `kSymmetryTolerance` of its largest entry),
/// positive definite, and its principal moments must satisfy the triangle
/// inequalities I_1 + I_2 >= I_3 (within the same relative tolerance), which
/// every mass distribution does.
std::string_view inertia_defect(const Matrix3d& inertia);

/// Relative tolerance of inertia_defect: 1e-9 admits tensors typed with nine or
/// more significant digits and a tensor rotated in double precision (rounding
/// of order 1e-16 relative), and refuses any asymmetry a user could mean.
inline constexpr double kSymmetryTolerance = 1.0e-9;

}  // namespace physim::rigid
