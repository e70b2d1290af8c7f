#include "physim/forces/spring_force.hpp"

#include <algorithm>
#include <cmath>

#include "physim/core/thread_pool.hpp"

namespace physim::forces {

namespace {

/// Spring k's force on its first end, f_a; false (and no force) at length 0.
/// The one expression both the serial and the parallel pass use.
inline bool spring_force_on_a(const SpringSet& springs, std::size_t s, const Eigen::Ref<const Matrix3Xd>& x,
                              const Eigen::Ref<const Matrix3Xd>& v, Vec3& fa) {
  const int a = springs.i[s];
  const int b = springs.j[s];
  const Vec3 l = x.col(a) - x.col(b);
  const double length = l.norm();
  if (!(length > 0.0)) return false;  // see CAUTION in the header
  const Vec3 direction = l / length;
  const double relative_speed = (v.col(a) - v.col(b)).dot(direction);
  const double magnitude =
      springs.stiffness[s] * (length - springs.rest_length[s]) + springs.damping[s] * relative_speed;
  fa = -magnitude * direction;
  return true;
}

}  // namespace

void accumulate_springs(const SpringSet& springs, const Eigen::Ref<const Matrix3Xd>& x,
                        const Eigen::Ref<const Matrix3Xd>& v, Matrix3Xd& f) {
  const Index count = springs.size();
  Vec3 fa;
  for (Index k = 0; k < count; ++k) {
    const auto s = static_cast<size_t>(k);
    if (!spring_force_on_a(springs, s, x, v, fa)) continue;
    f.col(springs.i[s]) += fa;
    f.col(springs.j[s]) -= fa;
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
    Vec3 fa;
    for (long k = begin; k < end; ++k) {
      const auto s = static_cast<std::size_t>(k);
      job.scratch.active[s] = spring_force_on_a(job.springs, s, job.x, job.v, fa) ? 1 : 0;
      if (job.scratch.active[s]) job.scratch.spring_force.col(k) = fa;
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
