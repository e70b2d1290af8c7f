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

namespace {

/// 1/k of a unit impulse direction d at lever r: k = 1/M + d.((I_w^-1 (r x d)) x r).
double effective_inverse_mass(double inv_mass, const Eigen::Matrix3d& inv_inertia, const Vec3& r, const Vec3& d) {
  return inv_mass + d.dot((inv_inertia * r.cross(d)).cross(r));
}

struct Point {
  Vec3 lever;
  double target_normal_speed = 0.0;
  double normal_impulse = 0.0;       ///< accumulated J_n >= 0
  Vec3 friction_impulse = Vec3::Zero();  ///< accumulated J_t, |J_t| <= mu J_n
};

}  // namespace

bool resolve_body_plane_contacts(const Model& model, VectorXd& y, double bounce_speed, BodyContactTotals& totals) {
  bool changed = false;
  BodyView b(model.layout, y);
  for (Index k = 0; k < model.body_count(); ++k) {
    const auto i = static_cast<std::size_t>(k);
    const double inv_mass = model.bodies.inv_mass[i];
    const Eigen::Matrix3d rot = rigid::unit_quaternion(b.q.col(k)).toRotationMatrix();
    const Eigen::Matrix3d inv_inertia = rigid::world_inverse_inertia(rot, model.bodies.inv_inertia[i]);
    for (const Plane& plane : model.planes) {
      const Vec3& n = plane.normal;
      std::array<Vec3, 8> candidates;
      const int count = support_points(model, y, k, n, candidates.data());
      std::array<Point, 8> points;
      int touching = 0;
      double deepest = 0.0;
      const Vec3 x = b.x.col(k);
      for (int c = 0; c < count; ++c) {
        const Vec3& p = candidates[static_cast<std::size_t>(c)];
        const double gap = plane.normal.dot(p - plane.point);
        if (!(gap < 0.0) || !within_extent(plane, p)) continue;
        const Vec3 r = p - x;
        const Vec3 v = b.P.col(k) * inv_mass + (inv_inertia * b.L.col(k)).cross(r);
        const double vn = n.dot(v);
        Point& point = points[static_cast<std::size_t>(touching++)];
        point = Point{r, vn < -bounce_speed ? -plane.restitution * vn : 0.0};
        deepest = std::min(deepest, gap);
      }
      if (touching == 0) continue;
      totals.contacts += touching;

      // Sequential impulses on the accumulated impulses (clamped, so that later
      // points may take back what earlier ones pushed too hard).
      for (int sweep = 0; sweep < kBodyContactIterations; ++sweep) {
        for (int c = 0; c < touching; ++c) {
          Point& point = points[static_cast<std::size_t>(c)];
          const Vec3& r = point.lever;
          auto velocity = [&] { return Vec3(b.P.col(k) * inv_mass + (inv_inertia * b.L.col(k)).cross(r)); };
          auto apply = [&](const Vec3& impulse) {
            b.P.col(k) += impulse;
            b.L.col(k) += r.cross(impulse);
          };
          // Normal.
          const double vn = n.dot(velocity());
          const double kn = effective_inverse_mass(inv_mass, inv_inertia, r, n);
          const double jn = std::max(0.0, point.normal_impulse + (point.target_normal_speed - vn) / kn);
          apply((jn - point.normal_impulse) * n);
          point.normal_impulse = jn;
          // Friction: towards zero tangential velocity, inside the Coulomb disc.
          if (plane.friction > 0.0) {
            const Vec3 v = velocity();
            const Vec3 vt = v - n.dot(v) * n;
            const double speed = vt.norm();
            Vec3 jt = point.friction_impulse;
            if (speed > 0.0) {
              const Vec3 t = vt / speed;
              jt -= speed / effective_inverse_mass(inv_mass, inv_inertia, r, t) * t;
            }
            const double limit = plane.friction * point.normal_impulse;
            if (jt.norm() > limit) jt *= limit / jt.norm();
            apply(jt - point.friction_impulse);
            point.friction_impulse = jt;
          }
        }
      }
      for (int c = 0; c < touching; ++c) totals.impulse += points[static_cast<std::size_t>(c)].normal_impulse;
      // Out of the plane by the deepest penetration.
      b.x.col(k) -= deepest * n;
      changed = true;
    }
  }
  return changed;
}

}  // namespace physim::collision
