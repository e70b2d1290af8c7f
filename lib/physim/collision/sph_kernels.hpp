#pragma once
/// The SPH kernels of Position Based Fluids (Macklin & Müller 2013, after
/// Müller et al. 2003): poly6 for densities, the spiky gradient for forces and
/// position corrections, both of support h (zero from r >= h).
///
///   W(r)    = 315 / (64 pi h^9) (h^2 - r^2)^3                [1/m^3]
///   grad W  = -45 / (pi h^6) (h - r)^2 r/|r|                 [1/m^4]
#include <cmath>

namespace physim::collision {

struct SphKernels {
  explicit SphKernels(double h)
      : h(h), h2(h * h), poly6(315.0 / (64.0 * M_PI * std::pow(h, 9))), spiky(-45.0 / (M_PI * std::pow(h, 6))) {}

  /// W at squared distance r2 [1/m^3].
  double w(double r2) const {
    if (r2 >= h2) return 0.0;
    const double d = h2 - r2;
    return poly6 * d * d * d;
  }
  /// |grad W| / r at distance r > 0, so that grad W = gradient_over_r(r) * (x_i - x_j)
  /// [1/m^5]; 0 at r = 0 (no direction) and from r >= h.
  double gradient_over_r(double r) const {
    if (!(r > 0.0) || r >= h) return 0.0;
    const double d = h - r;
    return spiky * d * d / r;
  }

  /// The part of W's unit integral beyond a plane at signed distance d from
  /// the centre (d > 0: the plane is in front of it): F(d) = integral over z > d
  /// of (pi/4) poly6 (h^2 - z^2)^4 dz (a slab of W integrated over its plane),
  /// 1/2 at d = 0, 0 from d >= h, 1 - F(-d) for d < 0. Dimensionless.
  double beyond_plane(double d) const {
    if (d < 0.0) return 1.0 - beyond_plane(-d);
    if (d >= h) return 0.0;
    auto antiderivative = [this](double z) {
      const double z2 = z * z, h4 = h2 * h2;
      return z * (h4 * h4 + z2 * (-4.0 / 3.0 * h4 * h2 + z2 * (6.0 / 5.0 * h4 + z2 * (-4.0 / 7.0 * h2 + z2 / 9.0))));
    };
    return 0.25 * M_PI * poly6 * (antiderivative(h) - antiderivative(d));
  }
  /// dF/dd = -(pi/4) poly6 (h^2 - d^2)^4 for |d| < h, else 0 [1/m].
  double beyond_plane_slope(double d) const {
    if (!(std::abs(d) < h)) return 0.0;
    const double e = h2 - d * d;
    return -0.25 * M_PI * poly6 * (e * e) * (e * e);
  }

  double h, h2, poly6, spiky;
};

/// The kernel sum at a point of a full cubic lattice of spacing s (itself
/// included) for support h: the number density an interior point sees [1/m^3].
inline double lattice_kernel_sum(double s, double h) {
  const SphKernels kernels(h);
  const int reach = static_cast<int>(std::ceil(h / s));
  double sum = 0.0;
  for (int k = -reach; k <= reach; ++k) {
    for (int j = -reach; j <= reach; ++j) {
      for (int i = -reach; i <= reach; ++i) sum += kernels.w(s * s * static_cast<double>(i * i + j * j + k * k));
    }
  }
  return sum;
}

}  // namespace physim::collision
