#include "physim/forces/spring_force.hpp"

#include <algorithm>
#include <cmath>

#include "physim/core/thread_pool.hpp"

namespace physim::forces {

namespace {

/// The spring arrays and the particle-major (stride 3) positions and velocities
/// as raw pointers: the hot loop reads each array sequentially and the two
/// ends' rows directly, without Eigen's column views.
struct SpringArrays {
  const int* a;
  const int* b;
  const double* rest;
  const double* stiffness;
  const double* damping;
  const double* x;
  const double* v;

  SpringArrays(const SpringSet& springs, const double* x_data, const double* v_data)
      : a(springs.i.data()),
        b(springs.j.data()),
        rest(springs.rest_length.data()),
        stiffness(springs.stiffness.data()),
        damping(springs.damping.data()),
        x(x_data),
        v(v_data) {}

  /// Spring k's force on its first end, f_a; false (and no force) at length 0.
  /// The one expression both the serial and the parallel pass use:
  /// l = x_a - x_b, L = |l|, d = l (1 / L), f_a = -(ks (L - r) + kd (v_a - v_b).d) d.
  bool force_on_a(std::size_t k, double* fa) const {
    const double* xa = x + 3 * a[k];
    const double* xb = x + 3 * b[k];
    const double l0 = xa[0] - xb[0], l1 = xa[1] - xb[1], l2 = xa[2] - xb[2];
    const double length = std::sqrt(l0 * l0 + l1 * l1 + l2 * l2);
    if (!(length > 0.0)) return false;  // see CAUTION in the header
    const double inv_length = 1.0 / length;
    const double d0 = l0 * inv_length, d1 = l1 * inv_length, d2 = l2 * inv_length;
    const double* va = v + 3 * a[k];
    const double* vb = v + 3 * b[k];
    const double rate = (va[0] - vb[0]) * d0 + (va[1] - vb[1]) * d1 + (va[2] - vb[2]) * d2;
    const double minus_magnitude = -(stiffness[k] * (length - rest[k]) + damping[k] * rate);
    fa[0] = minus_magnitude * d0;
    fa[1] = minus_magnitude * d1;
    fa[2] = minus_magnitude * d2;
    return true;
  }
};

}  // namespace

void accumulate_springs(const SpringSet& springs, const Eigen::Ref<const Matrix3Xd>& x,
                        const Eigen::Ref<const Matrix3Xd>& v, Matrix3Xd& f) {
  const std::size_t count = springs.i.size();
  if (count == 0) return;
  if (x.outerStride() != 3 || v.outerStride() != 3) {
    // Not particle-major with stride 3 (a strided view): the same pass over copies.
    const Matrix3Xd xc = x, vc = v;
    accumulate_springs(springs, xc, vc, f);
    return;
  }
  const SpringArrays arrays(springs, x.data(), v.data());
  double* const force = f.data();
  double fa[3];
  for (std::size_t k = 0; k < count; ++k) {
    if (!arrays.force_on_a(k, fa)) continue;
    double* f_a = force + 3 * arrays.a[k];
    double* f_b = force + 3 * arrays.b[k];
    f_a[0] += fa[0];
    f_a[1] += fa[1];
    f_a[2] += fa[2];
    f_b[0] -= fa[0];
    f_b[1] -= fa[1];
    f_b[2] -= fa[2];
  }
}

SpringScratch::SpringScratch(const SpringSet& springs, Index particle_count)
    : incidence_offsets(static_cast<std::size_t>(particle_count) + 1, 0),
      incidence(2 * static_cast<std::size_t>(springs.size())),
      spring_force(3, springs.size()),
      active(static_cast<std::size_t>(springs.size()), 0) {
  // Counting sort of the ends by particle, stable in the spring index.
  for (Index k = 0; k < springs.size(); ++k) {
    ++incidence_offsets[static_cast<std::size_t>(springs.i[static_cast<std::size_t>(k)]) + 1];
    ++incidence_offsets[static_cast<std::size_t>(springs.j[static_cast<std::size_t>(k)]) + 1];
  }
  for (std::size_t i = 0; i + 1 < incidence_offsets.size(); ++i) incidence_offsets[i + 1] += incidence_offsets[i];
  std::vector<int> next(incidence_offsets.begin(), incidence_offsets.end() - 1);
  for (Index k = 0; k < springs.size(); ++k) {
    const auto s = static_cast<std::size_t>(k);
    incidence[static_cast<std::size_t>(next[static_cast<std::size_t>(springs.i[s])]++)] = static_cast<int>(2 * k);
    incidence[static_cast<std::size_t>(next[static_cast<std::size_t>(springs.j[s])]++)] = static_cast<int>(2 * k + 1);
  }
}

void accumulate_springs_parallel(const SpringSet& springs, const Eigen::Ref<const Matrix3Xd>& x,
                                 const Eigen::Ref<const Matrix3Xd>& v, Matrix3Xd& f, SpringScratch& scratch,
                                 ThreadPool& pool) {
  if (x.outerStride() != 3 || v.outerStride() != 3) {
    accumulate_springs(springs, x, v, f);  // the same bits, serially
    return;
  }
  // One reference captured, so std::function holds the lambdas without allocating.
  struct Job {
    const SpringSet& springs;
    const Eigen::Ref<const Matrix3Xd>& x;
    const Eigen::Ref<const Matrix3Xd>& v;
    Matrix3Xd& f;
    SpringScratch& scratch;
    long spring_count, particle_count;
    int tasks;
  } job{springs, x, v, f, scratch, static_cast<long>(springs.size()), static_cast<long>(f.cols()),
        pool.thread_count()};

  // Every spring's force, in parallel over springs.
  pool.run(job.tasks, [&job](int task) {
    const long begin = job.spring_count * task / job.tasks;
    const long end = job.spring_count * (task + 1) / job.tasks;
    const SpringArrays arrays(job.springs, job.x.data(), job.v.data());
    double* const force = job.scratch.spring_force.data();
    unsigned char* const active = job.scratch.active.data();
    for (long k = begin; k < end; ++k) {
      const auto s = static_cast<std::size_t>(k);
      active[s] = arrays.force_on_a(s, force + 3 * s) ? 1 : 0;
    }
  });
  // Every particle's sum, in the serial loop's order, in parallel over particles.
  pool.run(job.tasks, [&job](int task) {
    const long begin = job.particle_count * task / job.tasks;
    const long end = job.particle_count * (task + 1) / job.tasks;
    const std::vector<int>& offsets = job.scratch.incidence_offsets;
    for (long i = begin; i < end; ++i) {
      for (int e = offsets[static_cast<std::size_t>(i)]; e < offsets[static_cast<std::size_t>(i) + 1]; ++e) {
        const int entry = job.scratch.incidence[static_cast<std::size_t>(e)];
        const int k = entry >> 1;
        if (!job.scratch.active[static_cast<std::size_t>(k)]) continue;
        if ((entry & 1) == 0) {
          job.f.col(i) += job.scratch.spring_force.col(k);
        } else {
          job.f.col(i) -= job.scratch.spring_force.col(k);
        }
      }
    }
  });
}

double spring_potential(const SpringSet& springs, const Eigen::Ref<const Matrix3Xd>& x) {
  double u = 0.0;
  for (Index k = 0; k < springs.size(); ++k) {
    const auto s = static_cast<size_t>(k);
    const double stretch = (x.col(springs.i[s]) - x.col(springs.j[s])).norm() - springs.rest_length[s];
    u += 0.5 * springs.stiffness[s] * stretch * stretch;
  }
  return u;
}

namespace {

using Mat3 = Eigen::Matrix3d;

// Appends the four 3x3 blocks of a spring between a and b whose block for
// (a, a) is `block`: +block on (a, a) and (b, b), -block on (a, b) and (b, a).
void append_pair_blocks(int a, int b, const Mat3& block, std::vector<Triplet>& out) {
  const Index row_a = 3 * static_cast<Index>(a);
  const Index row_b = 3 * static_cast<Index>(b);
  for (Index c = 0; c < 3; ++c) {
    for (Index r = 0; r < 3; ++r) {
      const double value = block(r, c);
      out.emplace_back(row_a + r, row_a + c, value);
      out.emplace_back(row_b + r, row_b + c, value);
      out.emplace_back(row_a + r, row_b + c, -value);
      out.emplace_back(row_b + r, row_a + c, -value);
    }
  }
}

}  // namespace

void add_spring_jacobians(const SpringSet& springs, const Eigen::Ref<const Matrix3Xd>& x,
                          std::vector<Triplet>& dfdx, std::vector<Triplet>& dfdv,
                          bool clamp_compression) {
  const Index count = springs.size();
  for (Index k = 0; k < count; ++k) {
    const auto s = static_cast<size_t>(k);
    const int a = springs.i[s];
    const int b = springs.j[s];
    const double ks = springs.stiffness[s];
    const double kd = springs.damping[s];
    const double rest = springs.rest_length[s];

    // Geometry; a zero-length spring has no direction (see CAUTION in the header).
    const Vec3 l = x.col(a) - x.col(b);
    const double length = l.norm();
    const bool has_direction = length > 0.0;
    const Vec3 d = has_direction ? Vec3(l / length) : Vec3::Zero();
    const Mat3 outer = d * d.transpose();

    // Stiffness block -ks [alpha I + (1 - alpha) d d^T], alpha clamped at 0 if asked.
    if (ks != 0.0) {
      Mat3 block = Mat3::Zero();
      if (has_direction) {
        double alpha = 1.0 - rest / length;
        if (clamp_compression) alpha = std::max(alpha, 0.0);
        block = -ks * (alpha * Mat3::Identity() + (1.0 - alpha) * outer);
      } else if (rest == 0.0) {
        block = -ks * Mat3::Identity();
      }
      append_pair_blocks(a, b, block, dfdx);
    }

    // Damper block -kd d d^T (zero without a direction).
    if (kd != 0.0) append_pair_blocks(a, b, Mat3(-kd * outer), dfdv);
  }
}

}  // namespace physim::forces
