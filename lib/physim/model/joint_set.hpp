#pragma once
/// Joints between two rigid bodies, or a body and the world (scenes/README.md
/// "Joints"): equality rows of the Lagrange-multiplier solve
/// (constraints/constraint_solver.hpp), one file per kind in constraints/
/// (<kind>_joint.cpp), listed in constraints/joint_kinds.cpp.
///
/// Each joint keeps, in each body's frame, the anchor point and a frame
/// F = [e0 | e1 | e2] (orthonormal columns) that coincide in the world at t = 0:
/// e0 is the hinge or slider axis (universal: a1, and e1 = a2). At time t the
/// world frames are A_i = R_a e_i^a and B_i = R_b e_i^b (world end: R_b = I),
/// and the rows are built from three kinds of scalar function:
///   point   p_a - p_b                        (3 rows, [m])
///   angle   A_i . B_j                        (1 row, [1]: 0 while A_i stays normal to B_j)
///   offset  (p_a - p_b) . B_j                (1 row, [m])
/// ball: point; hinge: point, A0.B1, A0.B2; universal: point, A0.B1; fixed: point,
/// A0.B1, A1.B2, A2.B0; slider: the three angles of fixed and the offsets along B1, B2.
#include <vector>

#include <Eigen/Dense>

#include "physim/core/types.hpp"

namespace physim::constraints {

/// The kinds of joint, in the order of the kind table (constraints/joint_kinds.cpp).
enum class JointType { kBall, kHinge, kSlider, kUniversal, kFixed, kCount };

/// The types' names in scenes and output, in JointType order.
inline constexpr const char* kJointTypeNames[] = {"ball", "hinge", "slider", "universal", "fixed"};

/// Rows per joint of each type (the kind table's `rows` agree: tests/constraints/joint_test.cpp).
inline constexpr int kJointRows[] = {3, 5, 5, 4, 6};
inline constexpr int joint_rows(JointType t) { return kJointRows[static_cast<int>(t)]; }

/// Joint parameters as structure-of-arrays; body_b = -1 is the world.
struct JointSet {
  std::vector<JointType> type;
  std::vector<int> body_a, body_b;           ///< body indices; body_b -1: the world
  std::vector<Vec3> anchor_a, anchor_b;      ///< [m] the anchor in each body's frame (world: world point)
  std::vector<Eigen::Matrix3d> frame_a, frame_b;  ///< F in each body's frame (world: world axes)
  std::vector<int> source;                   ///< index in ConstraintSet::labels
  Index size() const { return static_cast<Index>(type.size()); }
  Index row_count() const {
    Index rows = 0;
    for (JointType t : type) rows += joint_rows(t);
    return rows;
  }
};

}  // namespace physim::constraints
