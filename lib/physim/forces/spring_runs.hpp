#pragma once
/// The spring pass of accumulate_springs() reorganised for speed, with the same
/// bits: springs grouped into *runs*, maximal stretches k0 .. k0 + n - 1 of the
/// spring list whose ends are particles a0 + t and b0 + t (t = 0 .. n - 1). The
/// generators emit cloths, ropes and lattices as such runs (a row's stretch
/// springs, a whole set of column springs, a row's diagonals), so a 128 x 128
/// cloth's 64 770 springs make 640 runs.
///
/// Two passes instead of one fused loop:
///  1. every spring's force on its first end, g_k, into a spring-major buffer:
///     a loop over a run reads consecutive particles, has no scatter, and the
///     compiler vectorises it (square roots and divisions four or eight at a
///     time; the function is built for AVX-512, AVX2 and baseline x86-64 and
///     picked at load time);
///  2. f_a += g_k and f_b -= g_k, a run at a time, again without gathers.
///
/// Why the bits do not change: in the serial loop particle p receives its
/// springs' forces in increasing spring order. A run holds p at most once as a
/// first end (spring k0 + p - a0) and at most once as a second end (spring
/// k0 + p - b0); pass 2 adds the second-end part of a run first exactly when
/// b0 > a0, so p still receives its forces in increasing spring order, from the
/// same expressions (IEEE square root and division are correctly rounded at
/// any vector width, and physim is built with -ffp-contract=off, so no clone
/// fuses a multiply and an add). Pass 2 parallelised over particle ranges keeps
/// that order for every particle whatever the range boundaries, so any thread
/// count gives the serial bits too.
///
/// A spring of length 0 has no force (CAUTION in spring_force.hpp); the serial
/// loop skips it, which for a force component of exactly -0 is not the same as
/// adding +0. Pass 1 counts such springs; when there is one, accumulate()
/// returns false before touching f and the caller runs the serial loop.
#include <vector>

#include "physim/core/types.hpp"
#include "physim/model/model.hpp"

namespace physim {
class ThreadPool;
}

namespace physim::forces {

/// Springs first .. first + count - 1, between particles a0 + t and b0 + t.
struct SpringRun {
  int first;
  int count;
  int a0;
  int b0;
};

/// Maximal runs of `springs`, in spring order; they cover every spring once.
std::vector<SpringRun> find_spring_runs(const SpringSet& springs);

/// The run-organised spring pass, built once per topology.
class SpringRunKernel {
 public:
  /// Runs shorter than this on average are not worth the second pass: the
  /// serial loop is kept (usable() false). A typical user-written spring list
  /// has runs of length 1; a generated cloth has runs of length ~100.
  static constexpr double kMinimumMeanRun = 8.0;
  /// Below this many springs one thread is faster than sharing the work (the
  /// two hand-offs of a pass cost about as much as this many springs).
  static constexpr Index kParallelSprings = 2048;

  SpringRunKernel() = default;
  SpringRunKernel(const SpringSet& springs, Index particle_count);

  bool usable() const { return usable_; }
  /// Whether this kernel was built from `springs` (it keeps a pointer to them).
  bool built_for(const SpringSet& springs) const { return springs_ == &springs; }
  std::size_t run_count() const { return runs_.size(); }

  /// f += every spring's force (x, v, f particle-major, 3 per particle), the
  /// bits of accumulate_springs(); on `pool`'s threads when given and worth it.
  /// false, with f unchanged, when a spring has length 0 (then call the serial loop).
  bool accumulate(const double* x, const double* v, double* f, ThreadPool* pool);

  /// What a fused step adds per particle before and after the springs.
  struct ParticleTerms {
    const double* mass = nullptr;      ///< gravity m g when `gravity` is set
    const double* inv_mass = nullptr;  ///< 1/m, 0 for fixed particles
    const double* gravity = nullptr;   ///< g [m/s^2], or null
    double drag = 0.0;                 ///< f -= drag v when > 0
  };
  /// One symplectic Euler step of a model whose only forces are gravity, drag
  /// and these springs, fused with the force evaluation: per particle
  /// f = 0 (+ m g) (- drag v) + springs, a = f / m, v += h a, x += h v, in the
  /// same operations as eval_derivative() followed by the integrator's kick
  /// and drift, so the same bits. `y` is [x | v], 6 per particle. false, with
  /// y unchanged, when a spring has length 0. With `finite`, also whether
  /// every new x and v is finite (tested as they are written).
  bool symplectic_euler_step(double h, double* y, const ParticleTerms& terms, ThreadPool* pool,
                             bool* finite = nullptr);

 private:
  struct Pass;
  /// Springs per block of forces computed at once (their forces stay in L1).
  static constexpr long kChunk = 128;
  /// The three force arrays (x, y, z components), N long each.
  void force_columns(double* f[3]);
  /// Adds to the force arrays of particles [begin, end) the forces of every
  /// spring with an end there; returns the count of zero-length springs met.
  int add_forces(long begin, long end, const double* x, const double* v);
  /// Pass 1 for particles [begin, end): their forces, starting from f's rows
  /// (accumulate) or from gravity and drag (the fused step), plus the springs.
  int gather(const Pass& pass, long begin, long end);
  /// Pass 2: the forces back into f's rows, or the kick and drift; false when
  /// the kick and drift wrote a value that is not finite.
  bool scatter(const Pass& pass, long begin, long end);
  bool run_passes(const Pass& pass, ThreadPool* pool);
  int tasks_for(ThreadPool* pool) const;

  const SpringSet* springs_ = nullptr;
  Index particle_count_ = 0;
  std::vector<SpringRun> runs_;
  std::vector<double> columns_;  ///< forces, three arrays of N (x, y, z)
  std::vector<int> task_counts_;  ///< per task: zero-length springs met (pass 1), then 1 if it wrote a non-finite value (pass 2)
  bool finite_ = true;           ///< the last fused step wrote only finite values
  bool usable_ = false;
};

}  // namespace physim::forces
