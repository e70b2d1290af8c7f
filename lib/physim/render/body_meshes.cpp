#include "physim/render/body_meshes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

namespace physim::render {

namespace {

constexpr double kPi = std::numbers::pi;

struct Builder {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
  int add(const Vec3& v) {
    vertices.push_back(v);
    return static_cast<int>(vertices.size()) - 1;
  }
  /// Quad a b c d, counter-clockwise seen from outside.
  void quad(int a, int b, int c, int d) {
    triangles.push_back({a, b, c});
    triangles.push_back({a, c, d});
  }
  BodyMesh finish() const {
    BodyMesh mesh;
    mesh.vertices.resize(3, static_cast<Index>(vertices.size()));
    for (std::size_t k = 0; k < vertices.size(); ++k) mesh.vertices.col(static_cast<Index>(k)) = vertices[k];
    mesh.triangles = triangles;
    return mesh;
  }
};

/// Rings of a surface of revolution about z: ring i is the circle of radius
/// rho[i] at height z[i]; consecutive rings are joined by quads, and a ring of
/// radius 0 is a pole (one vertex, joined by triangles). Rings go bottom to top.
void revolve(Builder& b, const std::vector<double>& rho, const std::vector<double>& z) {
  std::vector<std::vector<int>> rings;
  for (std::size_t i = 0; i < rho.size(); ++i) {
    std::vector<int> ring;
    if (rho[i] == 0.0) {
      ring.push_back(b.add(Vec3(0.0, 0.0, z[i])));
    } else {
      for (int j = 0; j < kBodySegments; ++j) {
        const double phi = 2.0 * kPi * j / kBodySegments;
        ring.push_back(b.add(Vec3(rho[i] * std::cos(phi), rho[i] * std::sin(phi), z[i])));
      }
    }
    rings.push_back(ring);
  }
  for (std::size_t i = 0; i + 1 < rings.size(); ++i) {
    const std::vector<int>& lo = rings[i];
    const std::vector<int>& hi = rings[i + 1];
    for (int j = 0; j < kBodySegments; ++j) {
      const int j1 = (j + 1) % kBodySegments;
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

/// A flat disc cap at height z of radius r, facing +z (up) or -z.
void cap(Builder& b, double r, double z, bool up) {
  const int center = b.add(Vec3(0.0, 0.0, z));
  const int first = static_cast<int>(b.vertices.size());
  for (int j = 0; j < kBodySegments; ++j) {
    const double phi = 2.0 * kPi * j / kBodySegments;
    b.add(Vec3(r * std::cos(phi), r * std::sin(phi), z));
  }
  for (int j = 0; j < kBodySegments; ++j) {
    const int a = first + j;
    const int c = first + (j + 1) % kBodySegments;
    if (up) {
      b.triangles.push_back({center, a, c});
    } else {
      b.triangles.push_back({center, c, a});
    }
  }
}

/// Half a sphere's rings (the pole excluded) from the equator towards z sign.
void hemisphere_rings(double r, double z0, int sign, std::vector<double>& rho, std::vector<double>& z) {
  const int half = kBodyRings / 2;
  for (int i = 0; i <= half; ++i) {
    const double theta = 0.5 * kPi * i / half;  // from the equator
    rho.push_back(i == half ? 0.0 : r * std::cos(theta));
    z.push_back(z0 + sign * r * std::sin(theta));
  }
}

}  // namespace

BodyMesh body_mesh(const ShapeSize& shape) {
  Builder b;
  const Vec3& s = shape.size;
  switch (shape.shape) {
    case BodyShape::kBox: {
      const Vec3 h = 0.5 * s;
      // Each face: its outward axis n and two in-plane axes u, v with u x v = n.
      for (int axis = 0; axis < 3; ++axis) {
        for (const int sign : {-1, 1}) {
          Vec3 n = Vec3::Zero();
          n[axis] = sign;
          Vec3 u = Vec3::Zero();
          u[(axis + 1) % 3] = 1.0;
          const Vec3 v = n.cross(u);
          const Vec3 c = n.cwiseProduct(h);
          const Vec3 du = u.cwiseProduct(h), dv = v.cwiseProduct(h);  // v = +-e: keeps its sign
          const int p0 = b.add(c - du - dv), p1 = b.add(c + du - dv), p2 = b.add(c + du + dv), p3 = b.add(c - du + dv);
          b.quad(p0, p1, p2, p3);
        }
      }
      break;
    }
    case BodyShape::kSphere: {
      std::vector<double> rho, z;
      for (int i = 0; i <= kBodyRings; ++i) {
        const double theta = kPi * i / kBodyRings;  // from the south pole
        rho.push_back(i == 0 || i == kBodyRings ? 0.0 : s[0] * std::sin(theta));
        z.push_back(-s[0] * std::cos(theta));
      }
      revolve(b, rho, z);
      break;
    }
    case BodyShape::kCylinder: {
      const double r = s[0], h = 0.5 * s[1];
      revolve(b, {r, r}, {-h, h});
      cap(b, r, -h, false);
      cap(b, r, h, true);
      break;
    }
    case BodyShape::kCapsule: {
      const double r = s[0], h = 0.5 * s[1];
      std::vector<double> rho, z, top_rho, top_z;
      hemisphere_rings(r, -h, -1, rho, z);
      std::reverse(rho.begin(), rho.end());
      std::reverse(z.begin(), z.end());
      hemisphere_rings(r, h, 1, top_rho, top_z);
      rho.insert(rho.end(), top_rho.begin(), top_rho.end());
      z.insert(z.end(), top_z.begin(), top_z.end());
      revolve(b, rho, z);
      break;
    }
  }
  return b.finish();
}

double shadow_radius(const ShapeSize& shape) {
  const Vec3& s = shape.size;
  double volume = 0.0;
  switch (shape.shape) {
    case BodyShape::kSphere: return s[0];
    case BodyShape::kBox: volume = s[0] * s[1] * s[2]; break;
    case BodyShape::kCylinder: volume = kPi * s[0] * s[0] * s[1]; break;
    case BodyShape::kCapsule: volume = kPi * s[0] * s[0] * s[1] + 4.0 / 3.0 * kPi * s[0] * s[0] * s[0]; break;
  }
  return std::cbrt(3.0 * volume / (4.0 * kPi));
}

double bounding_radius(const ShapeSize& shape) {
  const Vec3& s = shape.size;
  switch (shape.shape) {
    case BodyShape::kSphere: return s[0];
    case BodyShape::kBox: return 0.5 * s.norm();
    case BodyShape::kCylinder: return std::hypot(s[0], 0.5 * s[1]);
    case BodyShape::kCapsule: return s[0] + 0.5 * s[1];
  }
  return 0.0;
}

Eigen::Matrix3d rotation(const Eigen::Vector4d& q) {
  const Eigen::Vector4d u = q.normalized();
  return Eigen::Quaterniond(u[0], u[1], u[2], u[3]).toRotationMatrix();
}

}  // namespace physim::render
