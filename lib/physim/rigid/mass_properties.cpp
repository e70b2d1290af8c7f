#include "physim/rigid/mass_properties.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace physim::rigid {

std::string_view to_string(Shape shape) {
  switch (shape) {
    case Shape::kSphere: return "sphere";
    case Shape::kBox: return "box";
    case Shape::kCapsule: return "capsule";
    case Shape::kCylinder: return "cylinder";
  }
  return "sphere";
}

namespace {

constexpr double kPi = std::numbers::pi;

double sphere_volume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }
double cylinder_volume(double r, double h) { return kPi * r * r * h; }

}  // namespace

double volume(const ShapeSize& s) {
  const double r = s.size[0];
  switch (s.shape) {
    case Shape::kSphere: return sphere_volume(r);
    case Shape::kBox: return s.size[0] * s.size[1] * s.size[2];
    case Shape::kCylinder: return cylinder_volume(r, s.size[1]);
    case Shape::kCapsule: return cylinder_volume(r, s.size[1]) + sphere_volume(r);
  }
  return 0.0;
}

Matrix3d inertia(const ShapeSize& s, double mass) {
  const double r = s.size[0];
  Vec3 d = Vec3::Zero();
  switch (s.shape) {
    case Shape::kSphere:
      d.setConstant(0.4 * mass * r * r);
      break;
    case Shape::kBox: {
      const Vec3 e2 = s.size.cwiseProduct(s.size);
      d = mass / 12.0 * Vec3(e2[1] + e2[2], e2[0] + e2[2], e2[0] + e2[1]);
      break;
    }
    case Shape::kCylinder: {
      const double h = s.size[1];
      const double axial = 0.5 * mass * r * r;
      const double transverse = mass * (3.0 * r * r + h * h) / 12.0;
      d = Vec3(transverse, transverse, axial);
      break;
    }
    case Shape::kCapsule: {
      const double h = s.size[1];
      const double v_c = cylinder_volume(r, h);
      const double v_s = sphere_volume(r);
      const double m_c = mass * v_c / (v_c + v_s);
      const double m_s = mass * v_s / (v_c + v_s);
      const double axial = 0.5 * m_c * r * r + 0.4 * m_s * r * r;
      const double transverse =
          m_c * (h * h / 12.0 + r * r / 4.0) + m_s * (0.4 * r * r + h * h / 4.0 + 3.0 * h * r / 8.0);
      d = Vec3(transverse, transverse, axial);
      break;
    }
  }
  return d.asDiagonal();
}

Matrix3d parallel_axis(const Matrix3d& inertia_com, double mass, const Vec3& offset) {
  return inertia_com + mass * (offset.squaredNorm() * Matrix3d::Identity() - offset * offset.transpose());
}

std::string_view inertia_defect(const Matrix3d& inertia) {
  const double scale = inertia.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) return "it is zero";
  if ((inertia - inertia.transpose()).cwiseAbs().maxCoeff() > kSymmetryTolerance * scale) {
    return "it is not symmetric";
  }
  const Matrix3d sym = 0.5 * (inertia + inertia.transpose());
  if (sym.llt().info() != Eigen::Success) return "it is not positive definite";
  Vec3 moments = Eigen::SelfAdjointEigenSolver<Matrix3d>(sym, Eigen::EigenvaluesOnly).eigenvalues();
  if (!(moments.minCoeff() > 0.0)) return "it is not positive definite";
  std::sort(moments.data(), moments.data() + 3);
  if (moments[0] + moments[1] < moments[2] * (1.0 - kSymmetryTolerance)) {
    return "its principal moments violate the triangle inequality I1 + I2 >= I3";
  }
  return {};
}

}  // namespace physim::rigid
