#pragma once
/// Mass properties of the rigid bodies (Baraff, "Rigid Body Simulation",
/// SIGGRAPH 2001 course notes, section 2.9): the volume and inertia of each
/// shape by closed form (its row in rigid/shape_table.hpp), the parallel-axis
/// theorem, and the check of an inertia tensor a scene gives. The body frame has
/// its origin at the centre of mass and the shape's symmetry axes as its axes.
#include <string_view>

#include "physim/model/body_shape.hpp"

namespace physim::rigid {

using Matrix3d = Eigen::Matrix3d;

/// The shape's name in scenes and output ("sphere", "box", ...).
std::string_view to_string(BodyShape shape);

/// Volume [m^3] of the solid shape.
double volume(const ShapeSize& shape);

/// Inertia tensor [kg m^2] of the solid shape of uniform density and mass `mass`,
/// about its centre of mass, in the body frame (diagonal: the frame is
/// principal; each shape's row gives its formula).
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
