#pragma once
/// Narrow phase between two rigid bodies: the contact manifold of a pair of
/// shapes at given poses. Each pair of shapes has its function in the pair
/// table (collision/shape_pairs.hpp, as Box2D registers one function per pair of
/// shape types); the functions put their shapes into the primitives of
/// collision/contact_primitives.hpp (sphere, capsule, box), whose routines
/// compute the points. A scene whose bodies could meet in a pair without a
/// function is refused at load time, so collide_shapes() always finds one.
///
/// Each point carries its world position (midway between the two surfaces), the
/// normal from A to B, the depth (> 0 penetrating, < 0 a gap, reported down to
/// -margin) and a feature id, the same for the same features of the two shapes
/// from step to step, which keys the warm start of the contact solver.
#include <cstdint>

#include "physim/core/types.hpp"
#include "physim/model/model.hpp"

namespace physim::collision {

/// Points of one manifold at most.
inline constexpr int kMaxManifoldPoints = 4;

/// Face-axis preference of the box-box test: an edge axis (or B's face) wins only
/// when its separation exceeds kFaceBiasRelative * the best face separation +
/// kFaceBiasAbsolute. Box2D uses 0.98 and 0.1 * its 5 mm slop for the same
/// purpose; with separations negative when penetrating, 0.95 still picks an
/// edge axis whose separation is 5 % better. 1e-5 m is well below any resting
/// depth (the slop) and above round-off at metre scale.
inline constexpr double kFaceBiasRelative = 0.95;
inline constexpr double kFaceBiasAbsolute = 1.0e-5;

/// A shape at a pose: centre of mass x and rotation R (body to world).
struct ShapePose {
  ShapeSize shape;
  Vec3 x = Vec3::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

struct ContactPoint {
  Vec3 position = Vec3::Zero();  ///< [m] world, midway between the surfaces
  Vec3 normal = Vec3::UnitZ();   ///< unit, from A towards B
  double depth = 0.0;            ///< [m] > 0: penetration; < 0: gap
  std::uint32_t feature = 0;     ///< which features touch (stable across steps)
};

/// The contact points of A and B whose depth is > -margin, into out[0..3];
/// returns how many (0 to kMaxManifoldPoints). Feature ids are distinct within
/// the manifold. The pair of shapes must have a function (shape_pairs.hpp).
int collide_shapes(const ShapePose& a, const ShapePose& b, double margin, ContactPoint* out);

/// Half extents [m] of the world axis-aligned box around a shape at a pose
/// (the shape's row, rigid/shape_table.hpp).
Vec3 shape_half_extents(const ShapePose& pose);

/// Closest points of segments [p1, q1] and [p2, q2]: parameters s, t in [0, 1]
/// (Ericson 5.1.9). Exposed for tests.
void closest_points_of_segments(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2, double& s,
                                double& t);

}  // namespace physim::collision
