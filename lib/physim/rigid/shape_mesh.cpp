#include "physim/rigid/shape_mesh.hpp"

#include <cmath>
#include <numbers>

namespace physim::rigid {

namespace {

constexpr double kPi = std::numbers::pi;

}  // namespace

int MeshBuilder::add(const Vec3& v) {
  vertices.push_back(v);
  return static_cast<int>(vertices.size()) - 1;
}

void MeshBuilder::quad(int a, int b, int c, int d) {
  triangles.push_back({a, b, c});
  triangles.push_back({a, c, d});
}

ShapeMesh MeshBuilder::finish() const {
  ShapeMesh mesh;
  mesh.vertices.resize(3, static_cast<Index>(vertices.size()));
  for (std::size_t k = 0; k < vertices.size(); ++k) mesh.vertices.col(static_cast<Index>(k)) = vertices[k];
  mesh.triangles = triangles;
  return mesh;
}

void revolve(MeshBuilder& b, const std::vector<double>& rho, const std::vector<double>& z) {
  std::vector<std::vector<int>> rings;
  for (std::size_t i = 0; i < rho.size(); ++i) {
    std::vector<int> ring;
    if (rho[i] == 0.0) {
      ring.push_back(b.add(Vec3(0.0, 0.0, z[i])));
    } else {
      for (int j = 0; j < kMeshSegments; ++j) {
        const double phi = 2.0 * kPi * j / kMeshSegments;
        ring.push_back(b.add(Vec3(rho[i] * std::cos(phi), rho[i] * std::sin(phi), z[i])));
      }
    }
    rings.push_back(ring);
  }
  for (std::size_t i = 0; i + 1 < rings.size(); ++i) {
    const std::vector<int>& lo = rings[i];
    const std::vector<int>& hi = rings[i + 1];
    for (int j = 0; j < kMeshSegments; ++j) {
      const int j1 = (j + 1) % kMeshSegments;
      if (lo.size() == 1) {
        b.triangles.push_back({lo[0], hi[static_cast<std::size_t>(j1)], hi[static_cast<std::size_t>(j)]});
      } else if (hi.size() == 1) {
        b.triangles.push_back({lo[static_cast<std::size_t>(j)], lo[static_cast<std::size_t>(j1)], hi[0]});
      } else {
        b.quad(lo[static_cast<std::size_t>(j)], lo[static_cast<std::size_t>(j1)], hi[static_cast<std::size_t>(j1)],
               hi[static_cast<std::size_t>(j)]);
      }
    }
  }
}

void disc(MeshBuilder& b, double r, double z, bool up) {
  const int center = b.add(Vec3(0.0, 0.0, z));
  const int first = static_cast<int>(b.vertices.size());
  for (int j = 0; j < kMeshSegments; ++j) {
    const double phi = 2.0 * kPi * j / kMeshSegments;
    b.add(Vec3(r * std::cos(phi), r * std::sin(phi), z));
  }
  for (int j = 0; j < kMeshSegments; ++j) {
    const int a = first + j;
    const int c = first + (j + 1) % kMeshSegments;
    if (up) {
      b.triangles.push_back({center, a, c});
    } else {
      b.triangles.push_back({center, c, a});
    }
  }
}

void hemisphere_rings(double r, double z0, int sign, std::vector<double>& rho, std::vector<double>& z) {
  const int half = kMeshRings / 2;
  for (int i = 0; i <= half; ++i) {
    const double theta = 0.5 * kPi * i / half;  // from the equator
    rho.push_back(i == half ? 0.0 : r * std::cos(theta));
    z.push_back(z0 + sign * r * std::sin(theta));
  }
}

}  // namespace physim::rigid
