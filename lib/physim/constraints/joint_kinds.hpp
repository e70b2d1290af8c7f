#pragma once
/// The joint kinds' table (one row each, written in its own file
/// <kind>_joint.cpp) and the rows of a JointSet (model/joint_set.hpp).
#include <array>
#include <string_view>

#include "physim/constraints/joint_geometry.hpp"

namespace physim::constraints {

struct JointKind {
  std::string_view name;  ///< in scenes and output
  int rows = 0;           ///< scalar rows (= kJointRows of its type)
  /// Fills rows [first, first + rows) at pose p (joint_geometry.hpp).
  void (*evaluate)(const JointPose& p, Index first, RowValues& rows) = nullptr;
  /// The joint's one free coordinate, angle [rad] or travel [m], or null for
  /// kinds with none or several (ball, universal, fixed).
  double (*coordinate)(const JointPose& p) = nullptr;
  std::string_view coordinate_unit;  ///< "rad" or "m", empty without a coordinate
};

const JointKind& ball_joint();
const JointKind& hinge_joint();
const JointKind& slider_joint();
const JointKind& universal_joint();
const JointKind& fixed_joint();

/// The rows in JointType order.
const std::array<const JointKind*, static_cast<std::size_t>(JointType::kCount)>& joint_kinds();
inline const JointKind& joint_kind(JointType t) { return *joint_kinds()[static_cast<std::size_t>(t)]; }

/// Appends the joints' rows to `topology`; bodies are ends `particle_count` + body, the world -1.
void append_joint_rows(const JointSet& joints, Index particle_count, RowTopology& topology);

/// Fills the joints' rows from `first` on at state s (s.bodies set).
void evaluate_joints(const JointSet& joints, Index first, const KinematicView& s, RowValues& rows);

/// The coordinate of joint k at s (0 for kinds without one).
double joint_coordinate(const JointSet& joints, Index k, const KinematicView& s);

}  // namespace physim::constraints
