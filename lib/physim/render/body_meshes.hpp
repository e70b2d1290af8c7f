#pragma once
/// Triangle meshes of the rigid-body shapes in their body frames (origin at the
/// centre of mass, symmetry axis along body z), tessellated once per run, and
/// placed in the world per frame: p_world = R(q) p_body + x.
#include <array>
#include <vector>

#include "physim/core/types.hpp"
#include "physim/model/model.hpp"

namespace physim::render {

struct BodyMesh {
  Matrix3Xd vertices;                         ///< [m] body frame
  std::vector<std::array<int, 3>> triangles;  ///< counter-clockwise seen from outside
};

/// Segments around the axis of spheres, capsules and cylinders: a sphere's
/// silhouette then lies within 1 - cos(pi/kBodySegments) = 0.48% of its radius.
constexpr int kBodySegments = 32;
/// Rings from pole to pole of a sphere (a capsule's two caps share them).
constexpr int kBodyRings = 16;

/// The mesh of one shape: a box has 24 vertices (4 per face, so that each face
/// is flat-shaded); a sphere is a UV sphere; a cylinder has a smooth side and
/// flat caps; a capsule is one smooth surface (hemispheres and side share rings).
BodyMesh body_mesh(const ShapeSize& shape);

/// The radius of the sphere of the same volume [m]: the blob shadow a body casts.
double shadow_radius(const ShapeSize& shape);
/// The radius of the smallest sphere about the centre that holds the shape [m]
/// (the automatic camera's bounds).
double bounding_radius(const ShapeSize& shape);

/// Rotation matrix (body to world) of a quaternion (w, x, y, z), normalised first.
Eigen::Matrix3d rotation(const Eigen::Vector4d& q);

}  // namespace physim::render
