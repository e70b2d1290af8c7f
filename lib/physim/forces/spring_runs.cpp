#include "physim/forces/spring_runs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "physim/core/finite.hpp"
#include "physim/core/simd_clones.hpp"
#include "physim/core/thread_pool.hpp"


namespace physim::forces {

namespace {

/// g_t = f_a of springs t = 0 .. n - 1 of a run whose ends' rows start at
/// xa / xb (positions) and va / vb (velocities), stride 3: the expression of
/// spring_force.cpp's force_on_a(), term for term. Returns the count of
/// springs of length 0 (their g is not meaningful). The loads are consecutive
/// rows, so the vectorised clones de-interleave them with permutes.
PHYSIM_SIMD_CLONES
int run_spring_forces(long n, const double* __restrict xa, const double* __restrict xb,
                      const double* __restrict va, const double* __restrict vb, const double* __restrict rest,
                      const double* __restrict stiffness, const double* __restrict damping, double* __restrict gx,
                      double* __restrict gy, double* __restrict gz) {
  int degenerate = 0;
  for (long t = 0; t < n; ++t) {
    const double l0 = xa[3 * t] - xb[3 * t];
    const double l1 = xa[3 * t + 1] - xb[3 * t + 1];
    const double l2 = xa[3 * t + 2] - xb[3 * t + 2];
    const double length = std::sqrt(l0 * l0 + l1 * l1 + l2 * l2);
    degenerate += length > 0.0 ? 0 : 1;
    const double inv_length = 1.0 / length;
    const double d0 = l0 * inv_length, d1 = l1 * inv_length, d2 = l2 * inv_length;
    const double rate = (va[3 * t] - vb[3 * t]) * d0 + (va[3 * t + 1] - vb[3 * t + 1]) * d1 +
                        (va[3 * t + 2] - vb[3 * t + 2]) * d2;
    const double minus_magnitude = -(stiffness[t] * (length - rest[t]) + damping[t] * rate);
    gx[t] = minus_magnitude * d0;
    gy[t] = minus_magnitude * d1;
    gz[t] = minus_magnitude * d2;
  }
  return degenerate;
}

/// f_t += g_t, t = 0 .. n - 1 (one force component of the first ends).
PHYSIM_SIMD_CLONES
void add_run(long n, double* __restrict f, const double* __restrict g) {
  for (long t = 0; t < n; ++t) f[t] += g[t];
}

/// f_t -= g_t (one force component of the second ends).
PHYSIM_SIMD_CLONES
void subtract_run(long n, double* __restrict f, const double* __restrict g) {
  for (long t = 0; t < n; ++t) f[t] -= g[t];
}

/// f = 0 (+ m g) (- drag v) for particles [begin, end), f as three arrays, v
/// particle-major: the operations of accumulate_forces()'s setZero,
/// accumulate_gravity and accumulate_drag.
void start_forces(long begin, long end, const double* v, double* const f[3],
                  const SpringRunKernel::ParticleTerms& terms) {
  for (int c = 0; c < 3; ++c) {
    double* __restrict fc = f[c];
    for (long i = begin; i < end; ++i) fc[i] = 0.0;
    if (terms.gravity != nullptr) {
      const double g = terms.gravity[c];
      const double* __restrict mass = terms.mass;
      for (long i = begin; i < end; ++i) fc[i] += mass[i] * g;
    }
    if (terms.drag > 0.0) {
      for (long i = begin; i < end; ++i) fc[i] -= terms.drag * v[3 * i + c];
    }
  }
}

/// a = f / m, v += h a, x += h v for particles [begin, end) (x, v particle-major,
/// f as three arrays): eval_derivative()'s a = f w and
/// SymplecticEulerIntegrator's kick and drift. Returns whether every new x
/// and v is finite (core/finite.hpp's exponent test on the values as they are
/// written, so that the simulator need not read the rows again: on two
/// threads that read pulled every row into the caller's core each step).
PHYSIM_SIMD_CLONES
bool kick_drift(long begin, long end, double h, const double* __restrict inv_mass, const double* const f[3],
                double* __restrict x, double* __restrict v) {
  std::uint64_t marks = 0;
  const double* __restrict f0 = f[0];
  const double* __restrict f1 = f[1];
  const double* __restrict f2 = f[2];
  for (long i = begin; i < end; ++i) {
    const double w = inv_mass[i];
    const double a0 = f0[i] * w, a1 = f1[i] * w, a2 = f2[i] * w;
    // The new velocity from registers, not reloaded from v (a reload of a
    // just-stored lane stalls store forwarding).
    const double v0 = v[3 * i] + h * a0, v1 = v[3 * i + 1] + h * a1, v2 = v[3 * i + 2] + h * a2;
    v[3 * i] = v0;
    v[3 * i + 1] = v1;
    v[3 * i + 2] = v2;
    const double x0 = x[3 * i] + h * v0, x1 = x[3 * i + 1] + h * v1, x2 = x[3 * i + 2] + h * v2;
    x[3 * i] = x0;
    x[3 * i + 1] = x1;
    x[3 * i + 2] = x2;
    marks |= finite_mark(v0) | finite_mark(v1) | finite_mark(v2) | finite_mark(x0) | finite_mark(x1) |
             finite_mark(x2);
  }
  return finite_marks_ok(marks);
}

/// Rows [begin, end) of a particle-major array (3 per particle) into three arrays.
void split_rows(long begin, long end, const double* __restrict rows, double* const columns[3]) {
  for (long i = begin; i < end; ++i) {
    columns[0][i] = rows[3 * i];
    columns[1][i] = rows[3 * i + 1];
    columns[2][i] = rows[3 * i + 2];
  }
}

/// The inverse of split_rows().
void join_rows(long begin, long end, const double* const columns[3], double* __restrict rows) {
  for (long i = begin; i < end; ++i) {
    rows[3 * i] = columns[0][i];
    rows[3 * i + 1] = columns[1][i];
    rows[3 * i + 2] = columns[2][i];
  }
}

/// [lo, hi) of two ranges, empty ones (hi <= lo) ignored; empty when both are.
std::pair<long, long> span_of(long lo1, long hi1, long lo2, long hi2) {
  if (hi1 <= lo1) return {lo2, hi2};
  if (hi2 <= lo2) return {lo1, hi1};
  return {std::min(lo1, lo2), std::max(hi1, hi2)};
}

}  // namespace

std::vector<SpringRun> find_spring_runs(const SpringSet& springs) {
  std::vector<SpringRun> runs;
  const std::size_t count = springs.i.size();
  std::size_t k = 0;
  while (k < count) {
    std::size_t end = k + 1;
    while (end < count && springs.i[end] == springs.i[end - 1] + 1 && springs.j[end] == springs.j[end - 1] + 1) ++end;
    runs.push_back({static_cast<int>(k), static_cast<int>(end - k), springs.i[k], springs.j[k]});
    k = end;
  }
  return runs;
}

SpringRunKernel::SpringRunKernel(const SpringSet& springs, Index particle_count)
    : springs_(&springs), particle_count_(particle_count), runs_(find_spring_runs(springs)) {
  const auto count = static_cast<std::size_t>(springs.size());
  usable_ = count > 0 && static_cast<double>(count) >= kMinimumMeanRun * static_cast<double>(runs_.size());
  if (!usable_) {
    runs_.clear();
    return;
  }
  columns_.assign(3 * static_cast<std::size_t>(particle_count), 0.0);
}

void SpringRunKernel::force_columns(double* f[3]) {
  const auto n = static_cast<std::size_t>(particle_count_);
  for (int c = 0; c < 3; ++c) f[c] = columns_.data() + static_cast<std::size_t>(c) * n;
}

int SpringRunKernel::add_forces(long begin, long end, const double* x, const double* v) {
  const SpringSet& s = *springs_;
  double* f[3];
  force_columns(f);
  int degenerate = 0;
  alignas(64) double g[3][kChunk];
  for (const SpringRun& run : runs_) {
    // The springs of the run whose first (second) ends fall in [begin, end),
    // as offsets t into the run; the forces of the springs in between them.
    const long a_lo = std::max<long>(0, begin - run.a0), a_hi = std::min<long>(run.count, end - run.a0);
    const long b_lo = std::max<long>(0, begin - run.b0), b_hi = std::min<long>(run.count, end - run.b0);
    const auto [lo, hi] = span_of(a_lo, a_hi, b_lo, b_hi);
    for (long c0 = lo; c0 < hi; c0 += kChunk) {
      const long c1 = std::min<long>(hi, c0 + kChunk);
      const long k = run.first + c0;
      degenerate += run_spring_forces(c1 - c0, x + 3 * (run.a0 + c0), x + 3 * (run.b0 + c0), v + 3 * (run.a0 + c0),
                                      v + 3 * (run.b0 + c0), s.rest_length.data() + k, s.stiffness.data() + k,
                                      s.damping.data() + k, g[0], g[1], g[2]);
      const long ta = std::max(a_lo, c0), ta_end = std::min(a_hi, c1);
      const long tb = std::max(b_lo, c0), tb_end = std::min(b_hi, c1);
      const auto first_ends = [&] {
        for (int c = 0; c < 3; ++c) {
          if (ta_end > ta) add_run(ta_end - ta, f[c] + run.a0 + ta, g[c] + (ta - c0));
        }
      };
      const auto second_ends = [&] {
        for (int c = 0; c < 3; ++c) {
          if (tb_end > tb) subtract_run(tb_end - tb, f[c] + run.b0 + tb, g[c] + (tb - c0));
        }
      };
      // Particle p is spring first + p - a0's first end and first + p - b0's
      // second: the earlier spring's force goes first (header). Across chunks
      // the earlier spring is in the earlier chunk.
      if (run.b0 > run.a0) {
        second_ends();
        first_ends();
      } else {
        first_ends();
        second_ends();
      }
    }
  }
  return degenerate;
}

int SpringRunKernel::tasks_for(ThreadPool* pool) const {
  if (pool == nullptr || springs_->size() < kParallelSprings) return 1;
  return pool->thread_count();
}

/// What a parallel pass's tasks share; the lambdas capture only a reference
/// to it, so std::function keeps them in place instead of allocating.
struct SpringRunKernel::Pass {
  SpringRunKernel* kernel;
  const double* x;  ///< particle-major positions
  const double* v;  ///< particle-major velocities
  double* f;        ///< accumulate(): particle-major forces, in and out
  double* y;        ///< symplectic_euler_step(): the state [x | v]
  double h;
  const SpringRunKernel::ParticleTerms* terms;
  long particles;
  int tasks;

  long begin(int task) const { return particles * task / tasks; }
  long end(int task) const { return particles * (task + 1) / tasks; }
};

int SpringRunKernel::gather(const Pass& pass, long begin, long end) {
  double* f[3];
  force_columns(f);
  if (pass.terms == nullptr) {
    split_rows(begin, end, pass.f, f);
  } else {
    start_forces(begin, end, pass.v, f, *pass.terms);
  }
  return add_forces(begin, end, pass.x, pass.v);
}

bool SpringRunKernel::scatter(const Pass& pass, long begin, long end) {
  double* f[3];
  force_columns(f);
  if (pass.terms == nullptr) {
    join_rows(begin, end, f, pass.f);
    return true;
  }
  return kick_drift(begin, end, pass.h, pass.terms->inv_mass, f, pass.y, pass.y + 3 * pass.particles);
}

bool SpringRunKernel::run_passes(const Pass& pass, ThreadPool* pool) {
  if (pass.tasks == 1) {
    if (gather(pass, 0, pass.particles) != 0) return false;
    finite_ = scatter(pass, 0, pass.particles);
    return true;
  }
  // Pass 1 reads every particle's x and v; pass 2 writes a range of them
  // (the fused step) or of f, so a hand-off between the two.
  task_counts_.assign(static_cast<std::size_t>(pass.tasks), 0);
  pool->run(pass.tasks, [&pass](int task) {
    pass.kernel->task_counts_[static_cast<std::size_t>(task)] =
        pass.kernel->gather(pass, pass.begin(task), pass.end(task));
  });
  if (!std::all_of(task_counts_.begin(), task_counts_.end(), [](int d) { return d == 0; })) return false;
  pool->run(pass.tasks, [&pass](int task) {
    pass.kernel->task_counts_[static_cast<std::size_t>(task)] = pass.kernel->scatter(pass, pass.begin(task), pass.end(task)) ? 0 : 1;
  });
  finite_ = std::all_of(task_counts_.begin(), task_counts_.end(), [](int d) { return d == 0; });
  return true;
}

bool SpringRunKernel::accumulate(const double* x, const double* v, double* f, ThreadPool* pool) {
  const Pass pass{this, x, v, f, nullptr, 0.0, nullptr, static_cast<long>(particle_count_), tasks_for(pool)};
  return run_passes(pass, pool);
}

bool SpringRunKernel::symplectic_euler_step(double h, double* y, const ParticleTerms& terms, ThreadPool* pool,
                                            bool* finite) {
  const long particles = static_cast<long>(particle_count_);
  const Pass pass{this, y, y + 3 * particles, nullptr, y, h, &terms, particles, tasks_for(pool)};
  const bool taken = run_passes(pass, pool);
  if (finite != nullptr) *finite = taken && finite_;
  return taken;
}

}  // namespace physim::forces
