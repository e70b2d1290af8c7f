#include "physim/pbd/distance_projector.hpp"

#include <algorithm>
#include <cmath>

#include "physim/simd/kernels.hpp"

namespace physim::pbd {

DistanceProjector::DistanceProjector(const Model& model, Method method, int iterations, ThreadPool* pool,
                                     int parallel_minimum)
    : method_(method),
      iterations_(iterations),
      pool_(pool),
      parallel_minimum_(parallel_minimum),
      inv_mass_(model.particles.inv_mass),
      contacts_(model, pool, parallel_minimum) {
  // Constraints: the springs with stiffness > 0, in spring order, then coloured.
  std::vector<int> spring_of, a, b;
  for (Index k = 0; k < model.springs.size(); ++k) {
    const auto s = static_cast<std::size_t>(k);
    if (!(model.springs.stiffness[s] > 0.0)) continue;
    spring_of.push_back(static_cast<int>(k));
    a.push_back(model.springs.i[s]);
    b.push_back(model.springs.j[s]);
  }
  const Colouring colouring = colour_pairs(a, b, static_cast<int>(model.particle_count()));
  colouring_offsets_ = colouring.offsets;
  for (const int c : colouring.order) {
    const auto s = static_cast<std::size_t>(spring_of[static_cast<std::size_t>(c)]);
    a_.push_back(model.springs.i[s]);
    b_.push_back(model.springs.j[s]);
    rest_.push_back(model.springs.rest_length[s]);
    compliance_.push_back(1.0 / model.springs.stiffness[s]);
    damping_.push_back(model.springs.damping[s]);
    wa_.push_back(inv_mass_[static_cast<std::size_t>(a_.back())]);
    wb_.push_back(inv_mass_[static_cast<std::size_t>(b_.back())]);
  }
  const std::size_t count = a_.size();
  lambda_.assign(count, 0.0);
  alpha_tilde_.assign(count, 0.0);
  gamma_.assign(count, 0.0);
  inv_denominator_.assign(count, 0.0);
}

void DistanceProjector::sweep(int begin, int end, const double* x_start, double* p) {
  // The update of the header, four constraints at a time where AVX is enabled;
  // the constraints of a colour are independent, so grouping changes no bit.
  const simd::DistanceBlock block{a_.data(),     b_.data(),     wa_.data(),    wb_.data(),
                                  rest_.data(),  alpha_tilde_.data(), gamma_.data(), inv_denominator_.data(),
                                  lambda_.data(), x_start,      p,             method_ == Method::kXpbd};
  simd::project_distances(block, begin, end);
}

void DistanceProjector::project(double h, const double* x_start, double* p) {
  const std::size_t count = a_.size();
  const bool contacts = contacts_.active();
  if (count == 0 && !contacts) return;
  if (contacts) contacts_.begin_substep(x_start, p);

  // Per-substep constants, recomputed only when the substep changes.
  if (h != cached_h_) {
    const double inv_h2 = 1.0 / (h * h);
    for (std::size_t k = 0; k < count; ++k) {
      alpha_tilde_[k] = compliance_[k] * inv_h2;
      gamma_[k] = compliance_[k] * damping_[k] / h;
      // 1 / ((1 + gamma)(w_a + w_b) + alpha~), once per substep length instead of per sweep.
      const double w = inv_mass_[static_cast<std::size_t>(a_[k])] + inv_mass_[static_cast<std::size_t>(b_[k])];
      inv_denominator_[k] = w == 0.0 ? 0.0 : 1.0 / ((1.0 + gamma_[k]) * w + alpha_tilde_[k]);
    }
    cached_h_ = h;
  }
  std::fill(lambda_.begin(), lambda_.end(), 0.0);

  const int colours = colour_count();
  const int tasks = pool_ != nullptr ? pool_->thread_count() : 1;
  for (int iteration = 0; iteration < iterations_; ++iteration) {
    for (int c = 0; c < colours; ++c) {
      const int begin = colouring_offsets_[static_cast<std::size_t>(c)];
      const int end = colouring_offsets_[static_cast<std::size_t>(c) + 1];
      if (tasks == 1 || end - begin < parallel_minimum_) {
        sweep(begin, end, x_start, p);
        continue;
      }
      // Disjoint particles within a colour: any split gives the same bits. The
      // lambda captures one reference, so std::function stores it without allocating.
      struct Job {
        DistanceProjector* self;
        int begin, size, tasks;
        const double* x_start;
        double* p;
      } job{this, begin, end - begin, tasks, x_start, p};
      pool_->run(tasks, [&job](int task) {
        const long size = job.size;
        const int lo = job.begin + static_cast<int>(size * task / job.tasks);
        const int hi = job.begin + static_cast<int>(size * (task + 1) / job.tasks);
        job.self->sweep(lo, hi, job.x_start, job.p);
      });
    }
    if (contacts) contacts_.project(x_start, p);
  }
}

}  // namespace physim::pbd
