#include "physim/collision/body_plane_contact.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "physim/collision/geometry.hpp"
#include "physim/rigid/quaternion.hpp"

namespace physim::collision {

int support_points(const Model& model, const VectorXd& y, Index k, const Vec3& n, Vec3* points) {
  const ConstBodyView b(model.layout, y);
  const Eigen::Quaterniond q = rigid::unit_quaternion(b.q.col(k));
  const ShapeSize& shape = model.bodies.shape[static_cast<std::size_t>(k)];
  const Vec3 x = b.x.col(k);
  const Vec3 axis = q * Vec3::UnitZ();
  const double r = shape.size[0];
  switch (shape.shape) {
    case BodyShape::kSphere:
      points[0] = x - r * n;
      return 1;
    case BodyShape::kBox: {
      int count = 0;
      for (int sx = -1; sx <= 1; sx += 2) {
        for (int sy = -1; sy <= 1; sy += 2) {
          for (int sz = -1; sz <= 1; sz += 2) {
            points[count++] = x + q * (0.5 * Vec3(sx * shape.size[0], sy * shape.size[1], sz * shape.size[2]));
          }
        }
      }
      return count;
    }
    case BodyShape::kCapsule: {
      const Vec3 half = 0.5 * shape.size[1] * axis;
      points[0] = x + half - r * n;
      points[1] = x - half - r * n;
      return 2;
    }
    case BodyShape::kCylinder: {
      // Four rim points of each end disc, 90 degrees apart, starting from the
      // deepest one (towards -n within the disc's plane; any rim point when n
      // is along the axis). A cylinder on its side touches with the first point
      // of each disc; one standing on an end, even slightly tilted, with the
      // four of that disc (with only the deepest point it would pivot on its rim).
      const Vec3 half = 0.5 * shape.size[1] * axis;
      const Vec3 in_plane = -n + n.dot(axis) * axis;
      const double length = in_plane.norm();
      const Vec3 u = (length > 1e-9 ? Vec3(in_plane / length) : axis.unitOrthogonal()) * r;
      const Vec3 w = axis.cross(u);
      int count = 0;
      for (const Vec3& end : {Vec3(x + half), Vec3(x - half)}) {
        for (const Vec3& rim : {u, w, Vec3(-u), Vec3(-w)}) points[count++] = end + rim;
      }
      return count;
    }
  }
  return 0;
}

}  // namespace physim::collision
