#pragma once
/// Building blocks of the shapes' meshes (ShapeInfo::mesh): a builder, surfaces
/// of revolution about body z, flat discs, hemisphere rings. The round shapes
/// use kMeshSegments around their axis, so a sphere's silhouette lies within
/// 1 - cos(pi/kMeshSegments) = 0.48% of its radius.
#include <array>
#include <vector>

#include "physim/core/types.hpp"
#include "physim/rigid/shape_table.hpp"

namespace physim::rigid {

/// Segments around the axis of spheres, capsules and cylinders.
inline constexpr int kMeshSegments = 32;
/// Rings from pole to pole of a sphere (a capsule's two caps share them).
inline constexpr int kMeshRings = 16;

/// Vertices and triangles as they are added.
struct MeshBuilder {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
  /// Adds a vertex; returns its index.
  int add(const Vec3& v);
  /// Quad a b c d, counter-clockwise seen from outside: two triangles.
  void quad(int a, int b, int c, int d);
  ShapeMesh finish() const;
};

/// Rings of a surface of revolution about z: ring i is the circle of radius
/// rho[i] at height z[i]; consecutive rings are joined by quads, and a ring of
/// radius 0 is a pole (one vertex, joined by triangles). Rings go bottom to top.
void revolve(MeshBuilder& b, const std::vector<double>& rho, const std::vector<double>& z);

/// A flat disc of radius r at height z, facing +z (up) or -z.
void disc(MeshBuilder& b, double r, double z, bool up);

/// Half a sphere's rings of radius r centred at height z0, from the equator
/// towards z0 + sign r (the pole, radius 0, last): appended to rho and z.
void hemisphere_rings(double r, double z0, int sign, std::vector<double>& rho, std::vector<double>& z);

}  // namespace physim::rigid
