#pragma once
/// Narrow phase between two rigid bodies: the contact manifold of a pair of
/// shapes at given poses.
///
/// Every shape is reduced to one of three primitives: a sphere (centre, radius),
/// a capsule (segment, radius) or a box (half extents). A cylinder becomes the
/// largest primitive inside it: the capsule of its radius and overall length
/// when it is at least as long as wide (length >= 2 r), else the square prism of
/// side r sqrt(2) and its length. Inscribed, so it never reports a contact the
/// cylinder would not have; the price is a gap of up to r (1 - 1/sqrt(2)) at the
/// rim of a flat cylinder and rounded ends of a long one (a documented
/// approximation; against planes the cylinder is exact, body_plane_contact.hpp).
///
/// Pairs:
///  - sphere-sphere, capsule-sphere, capsule-capsule: closest points of the
///    centres / segments (Ericson, Real-Time Collision Detection 5.1.9), one
///    point; two (the ends of the overlap) for parallel capsules;
///  - box-sphere: the closest point of the box to the centre, or the face of
///    least penetration when the centre is inside;
///  - box-box: the separating-axis test on the 15 axes (3 + 3 face normals, 9
///    edge cross products) on the relative pose (Gottschalk's OBB test); face
///    axes are preferred unless an edge axis separates more by a tolerance
///    (kFaceBias), and A's faces over B's, so the manifold does not flicker
///    between equally good axes of a resting box. A face axis clips the
///    incident face (the face of the other box most anti-parallel to the
///    reference normal) against the reference face's side planes
///    (Sutherland-Hodgman) and keeps up to four of the points below the
///    reference face (deepest, farthest from it, largest triangle, largest
///    quadrilateral); an edge axis gives one point, midway between the closest
///    points of the two edges;
///  - box-capsule: spheres of the capsule's radius on the segment against the
///    box, at the segment's closest point to the box and, when that touches a
///    face, at the two ends of the part of the segment over that face (so a
///    capsule lying on a box has two points).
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
/// returns how many (0 to kMaxManifoldPoints).
int collide_shapes(const ShapePose& a, const ShapePose& b, double margin, ContactPoint* out);

/// Half extents [m] of the world axis-aligned box around a shape at a pose.
Vec3 shape_half_extents(const ShapePose& pose);

/// Closest points of segments [p1, q1] and [p2, q2]: parameters s, t in [0, 1]
/// (Ericson 5.1.9). Exposed for tests.
void closest_points_of_segments(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2, double& s,
                                double& t);

}  // namespace physim::collision
