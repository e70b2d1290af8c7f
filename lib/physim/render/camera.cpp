#include "physim/render/camera.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace physim::render {

namespace {

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

}  // namespace

void Bounds::add(const Vec3& center, double radius) {
  min = min.cwiseMin(center - Vec3::Constant(radius));
  max = max.cwiseMax(center + Vec3::Constant(radius));
}

double Bounds::radius() const {
  if (empty()) return kDefaultRadius;
  const double r = 0.5 * (max - min).norm();
  // A point (or a box far smaller than its distance from the origin) has no
  // scale of its own to frame.
  const double negligible = 1.0e-9 * (1.0 + center().norm());
  return r > negligible ? r : kDefaultRadius;
}

CameraDesc auto_camera(const Bounds& bounds, double fov_deg, const Vec3& up, double aspect) {
  // The bounding sphere fits a cone of half-angle a at distance R / sin(a);
  // a is the smaller half field of view, shrunk by the margin.
  const double half_v = 0.5 * radians(fov_deg);
  const double half_h = std::atan(std::tan(half_v) * aspect);
  const double half = (1.0 - kAutoMargin) * std::min(half_v, half_h);
  const double distance = bounds.radius() / std::sin(half);

  // kAutoViewDirection is written for +z up: rotate it to the scene's up.
  const Vec3 u = up.normalized();
  const Eigen::Quaterniond to_up = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), u);
  CameraDesc desc;
  desc.target = bounds.center();
  desc.eye = desc.target + distance * (to_up * kAutoViewDirection);
  desc.up = u;
  desc.fov_deg = fov_deg;
  return desc;
}

Camera::Camera(const CameraDesc& desc, double aspect, double near, double far)
    : eye_(desc.eye), fov_deg_(desc.fov_deg), aspect_(aspect), near_(near), far_(far) {
  forward_ = (desc.target - desc.eye).normalized();
  right_ = forward_.cross(desc.up).normalized();
  up_ = right_.cross(forward_);
}

Eigen::Matrix4d Camera::view() const {
  // Rows: right, up, -forward (eye space looks down -z), then translate.
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = right_.transpose();
  m.block<1, 3>(1, 0) = up_.transpose();
  m.block<1, 3>(2, 0) = -forward_.transpose();
  m(0, 3) = -right_.dot(eye_);
  m(1, 3) = -up_.dot(eye_);
  m(2, 3) = forward_.dot(eye_);
  return m;
}

Eigen::Matrix4d Camera::projection() const {
  // gluPerspective.
  const double f = 1.0 / std::tan(0.5 * radians(fov_deg_));
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = f / aspect_;
  p(1, 1) = f;
  p(2, 2) = (far_ + near_) / (near_ - far_);
  p(2, 3) = 2.0 * far_ * near_ / (near_ - far_);
  p(3, 2) = -1.0;
  return p;
}

Eigen::Vector2d Camera::to_pixel(const Vec3& world, int width, int height) const {
  const Eigen::Vector4d clip = projection() * view() * world.homogeneous();
  const double ndc_x = clip.x() / clip.w();
  const double ndc_y = clip.y() / clip.w();
  return {0.5 * (ndc_x + 1.0) * width, 0.5 * (1.0 - ndc_y) * height};
}

}  // namespace physim::render
