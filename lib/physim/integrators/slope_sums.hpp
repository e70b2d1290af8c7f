#pragma once
/// Combinations S = sum_j a_j k_j of Runge-Kutta stage slopes with the
/// coefficients a_j fixed at compile time: the stage states, solutions, error
/// estimates and dense-output coefficients of the explicit pairs (embedded_rk.hpp).
///
/// Each function is one loop over the components that forms S_i and finishes with
/// it at once. Per component it performs exactly the operations, with the same
/// operands in the same order, of the vector passes
///   sum = a_0 k_0;  sum += a_1 k_1;  ...;  out = y + h * sum
/// over the nonzero a_j, left to right (the order of the written-out stage sums
/// in Hairer's codes), so the bits are those of the separate passes. On a system
/// of a few unknowns (a Kepler orbit) count + 1 passes with the coefficients read
/// from a table would cost more than f itself; one loop with the coefficients as
/// constants costs a fraction of that.
///
/// Preconditions, all functions: every slope k[stage] used and every output is
/// sized like y (the caller sizes its buffers once, so the loops neither test nor
/// allocate); outputs alias no input.
#include <array>
#include <cstddef>
#include <span>

#include "physim/core/assert.hpp"
#include "physim/core/types.hpp"
#include "physim/integrators/step_control.hpp"

namespace physim::integrators {

/// The nonzero weights of a combination sum_j a_j k_j, with their stages, in
/// stage order. The functions below take a constexpr SlopeTerms with static
/// storage as a template argument (a reference: Clang 14 takes no class or
/// floating-point values as template arguments), so its weights are constants
/// in their loops.
struct SlopeTerms {
  static constexpr int kMaxTerms = 16;  ///< DOP853's 16 stages
  std::array<double, kMaxTerms> weight{};
  std::array<int, kMaxTerms> stage{};
  int count = 0;

  constexpr SlopeTerms() = default;
  /// The nonzero entries of `weights` (entry j belongs to stage j), left to right.
  /// Precondition: weights.size() <= kMaxTerms.
  constexpr explicit SlopeTerms(std::span<const double> weights) {
    PHYSIM_DEMAND(weights.size() <= static_cast<std::size_t>(kMaxTerms));
    for (std::size_t j = 0; j < weights.size(); ++j) {
      if (weights[j] == 0.0) continue;
      weight[static_cast<std::size_t>(count)] = weights[j];
      stage[static_cast<std::size_t>(count)] = static_cast<int>(j);
      ++count;
    }
  }
};

namespace detail {

/// The data of the slopes that `T` reads, in term order.
template <const SlopeTerms& T>
std::array<const double*, static_cast<std::size_t>(T.count)> slope_data(
    std::span<const VectorXd> k) {
  std::array<const double*, static_cast<std::size_t>(T.count)> data{};
  for (std::size_t j = 0; j < data.size(); ++j) {
    data[j] = k[static_cast<std::size_t>(T.stage[j])].data();
  }
  return data;
}

/// S_i = a_0 k_0,i + a_1 k_1,i + ... left to right.
template <const SlopeTerms& T>
inline double slope_sum_at(const std::array<const double*, static_cast<std::size_t>(T.count)>& data,
                           Index i) {
  double s = T.weight[0] * data[0][i];
  for (std::size_t j = 1; j < data.size(); ++j) s += T.weight[j] * data[j][i];
  return s;
}

/// Below this many components the loops run one component at a time. f writes
/// its slopes with whatever stores it likes; a 16-byte load of two values that
/// two 8-byte stores have just written cannot take them from the store buffer and
/// waits until the stores reach the cache. On a Kepler orbit (4 unknowns) that
/// wait, once per stage on the critical path, costs about 13% of the run time
/// (adaptive_bench, paired against Odeint). On larger systems the loop is long
/// enough to hide it and the vector loop does half the arithmetic (at 120
/// unknowns, 20 bodies, it is at least as fast).
inline constexpr Index kVectorFrom = 16;

/// body(i) for i = 0 .. n-1, scalar below kVectorFrom components.
template <class Body>
[[gnu::always_inline]] inline void for_each_component(Index n, Body body) {
  if (n < kVectorFrom) {
    for (Index i = 0; i < n; ++i) {
      body(i);
      // The counter becomes opaque to the optimiser (GCC and Clang), so it cannot
      // vectorise this loop; no instruction is emitted.
      asm("" : "+r"(i));
    }
  } else {
    for (Index i = 0; i < n; ++i) body(i);
  }
}

template <const SlopeTerms& T>
void slope_sum_loop(std::span<const VectorXd> k, double* __restrict sum, Index n) {
  const auto data = slope_data<T>(k);
  for_each_component(n, [&](Index i) { sum[i] = slope_sum_at<T>(data, i); });
}

template <const SlopeTerms& T>
void scaled_slope_sum_loop(std::span<const VectorXd> k, double scale, double* __restrict out,
                           Index n) {
  const auto data = slope_data<T>(k);
  for_each_component(n, [&](Index i) { out[i] = slope_sum_at<T>(data, i) * scale; });
}

template <const SlopeTerms& T>
void slope_step_loop(std::span<const VectorXd> k, const double* y, double h,
                     double* __restrict state, Index n) {
  const auto data = slope_data<T>(k);
  for_each_component(n, [&](Index i) { state[i] = y[i] + h * slope_sum_at<T>(data, i); });
}

template <const SlopeTerms& T>
void slope_step_loop(std::span<const VectorXd> k, const double* y, double h,
                     double* __restrict state, double* __restrict sum, Index n) {
  const auto data = slope_data<T>(k);
  for_each_component(n, [&](Index i) {
    const double s = slope_sum_at<T>(data, i);
    sum[i] = s;
    state[i] = y[i] + h * s;
  });
}

inline void folded_first_slope_step_loop(const double* k0, const double* y, double ha,
                                         double* __restrict state, Index n) {
  for_each_component(n, [&](Index i) { state[i] = y[i] + ha * k0[i]; });
}

template <const SlopeTerms& T>
WeightedError scaled_slope_sum_norm_loop(std::span<const VectorXd> k, double h, const double* y0,
                                         const double* y1, const ErrorControl& control,
                                         double* __restrict error, Index n) {
  const auto data = slope_data<T>(k);
  WeightedRmsNorm norm;
  for (Index i = 0; i < n; ++i) {
    const double e = slope_sum_at<T>(data, i) * h;
    error[i] = e;
    norm.add(i, e, y0[i], y1[i], control);
  }
  return norm.result(n);
}

}  // namespace detail

/// sum_i = S_i.
template <const SlopeTerms& T>
void slope_sum(std::span<const VectorXd> k, VectorXd& sum) {
  static_assert(T.count >= 1, "a combination needs a nonzero weight");
  PHYSIM_ASSERT(sum.size() == k[static_cast<std::size_t>(T.stage[0])].size());
  detail::slope_sum_loop<T>(k, sum.data(), sum.size());
}

/// out_i = S_i * scale (h sum d_j k_j: a dense-output coefficient).
template <const SlopeTerms& T>
void scaled_slope_sum(std::span<const VectorXd> k, double scale, VectorXd& out) {
  static_assert(T.count >= 1, "a combination needs a nonzero weight");
  PHYSIM_ASSERT(out.size() == k[static_cast<std::size_t>(T.stage[0])].size());
  detail::scaled_slope_sum_loop<T>(k, scale, out.data(), out.size());
}

/// state_i = y_i + h * S_i (a stage state).
template <const SlopeTerms& T>
void slope_step(std::span<const VectorXd> k, const VectorXd& y, double h, VectorXd& state) {
  static_assert(T.count >= 1, "a combination needs a nonzero weight");
  PHYSIM_ASSERT(state.size() == y.size());
  detail::slope_step_loop<T>(k, y.data(), h, state.data(), y.size());
}

/// sum_i = S_i and state_i = y_i + h * S_i (a solution and its slope sum).
template <const SlopeTerms& T>
void slope_step(std::span<const VectorXd> k, const VectorXd& y, double h, VectorXd& state,
                VectorXd& sum) {
  static_assert(T.count >= 1, "a combination needs a nonzero weight");
  PHYSIM_ASSERT(state.size() == y.size() && sum.size() == y.size());
  detail::slope_step_loop<T>(k, y.data(), h, state.data(), sum.data(), y.size());
}

/// state_i = y_i + (h * a) * k_0,i for T = {a on stage 0}: a second stage with h
/// folded into its one coefficient first, the association of dopri5.f's
/// Y1(I)=Y(I)+H*A21*K1(I).
template <const SlopeTerms& T>
void folded_first_slope_step(std::span<const VectorXd> k, const VectorXd& y, double h,
                             VectorXd& state) {
  static_assert(T.count == 1 && T.stage[0] == 0, "a folded stage has one term, on stage 0");
  PHYSIM_ASSERT(state.size() == y.size());
  detail::folded_first_slope_step_loop(k[0].data(), y.data(), h * T.weight[0], state.data(),
                                       y.size());
}

/// error_i = S_i * h and its weighted RMS norm between y0 and y1, in one loop:
/// the bits of scaled_slope_sum() followed by weighted_rms_norm().
template <const SlopeTerms& T>
WeightedError scaled_slope_sum_norm(std::span<const VectorXd> k, double h, const VectorXd& y0,
                                    const VectorXd& y1, const ErrorControl& control,
                                    VectorXd& error) {
  static_assert(T.count >= 1, "a combination needs a nonzero weight");
  PHYSIM_ASSERT(error.size() == y0.size() && y1.size() == y0.size());
  return detail::scaled_slope_sum_norm_loop<T>(k, h, y0.data(), y1.data(), control, error.data(),
                                               y0.size());
}

}  // namespace physim::integrators
