#include "physim/integrators/implicit_euler_integrator.hpp"
#include "physim/core/format.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "physim/integrators/second_order_split.hpp"

namespace physim::integrators {

namespace {

// True when `matrix` is compressed and stores exactly the pattern (outer, inner).
bool has_pattern(const SparseMatrix& matrix, const std::vector<int>& outer,
                 const std::vector<int>& inner) {
  if (!matrix.isCompressed()) return false;
  if (static_cast<std::size_t>(matrix.outerSize()) + 1 != outer.size()) return false;
  if (static_cast<std::size_t>(matrix.nonZeros()) != inner.size()) return false;
  return std::equal(outer.begin(), outer.end(), matrix.outerIndexPtr()) &&
         std::equal(inner.begin(), inner.end(), matrix.innerIndexPtr());
}

// Copies the pattern of a compressed matrix.
void copy_pattern(const SparseMatrix& matrix, std::vector<int>& outer, std::vector<int>& inner) {
  outer.assign(matrix.outerIndexPtr(), matrix.outerIndexPtr() + matrix.outerSize() + 1);
  inner.assign(matrix.innerIndexPtr(), matrix.innerIndexPtr() + matrix.nonZeros());
}

// Value index of entry (row, col) in the compressed `matrix`, which stores it.
Index slot_of(const SparseMatrix& matrix, Index row, Index col) {
  const int* inner = matrix.innerIndexPtr();
  const int* begin = inner + matrix.outerIndexPtr()[col];
  const int* end = inner + matrix.outerIndexPtr()[col + 1];
  return std::lower_bound(begin, end, static_cast<int>(row)) - inner;
}

}  // namespace

void ImplicitEulerIntegrator::rebuild_system_matrix(Index size) {
  // Pattern of A: the diagonal and every stored entry of D and K (values come later).
  std::vector<Triplet> entries;
  entries.reserve(static_cast<std::size_t>(size + dfdv_.nonZeros() + dfdq_.nonZeros()));
  for (Index i = 0; i < size; ++i) entries.emplace_back(i, i, 0.0);
  for (const SparseMatrix* jacobian : {&dfdv_, &dfdq_}) {
    for (Index col = 0; col < size; ++col) {
      for (SparseMatrix::InnerIterator it(*jacobian, col); it; ++it) {
        entries.emplace_back(it.row(), col, 0.0);
      }
    }
  }
  system_.resize(size, size);
  system_.setFromTriplets(entries.begin(), entries.end());

  // Where the diagonal and each stored entry of D and K land in A's values.
  diagonal_slots_.resize(static_cast<std::size_t>(size));
  for (Index i = 0; i < size; ++i) diagonal_slots_[static_cast<std::size_t>(i)] = slot_of(system_, i, i);
  const auto map_slots = [&](const SparseMatrix& jacobian, std::vector<Index>& slots) {
    slots.resize(static_cast<std::size_t>(jacobian.nonZeros()));
    for (Index col = 0; col < size; ++col) {
      for (Index k = jacobian.outerIndexPtr()[col]; k < jacobian.outerIndexPtr()[col + 1]; ++k) {
        slots[static_cast<std::size_t>(k)] = slot_of(system_, jacobian.innerIndexPtr()[k], col);
      }
    }
  };
  map_slots(dfdv_, dfdv_slots_);
  map_slots(dfdq_, dfdq_slots_);

  // Remember the Jacobians' patterns this map belongs to.
  copy_pattern(dfdv_, dfdv_outer_, dfdv_inner_);
  copy_pattern(dfdq_, dfdq_outer_, dfdq_inner_);
  ++matrix_rebuilds_;
}

void ImplicitEulerIntegrator::fill_system_matrix(double h) {
  // A = I - h S D S - h^2 S K S, entry by entry: A_ij = d_ij - h (s_i s_j) D_ij - h^2 (s_i s_j) K_ij.
  // s_i s_j is computed as one product, and each entry gets its terms in the same
  // order, so symmetric D and K give an exactly symmetric A.
  double* values = system_.valuePtr();
  std::fill(values, values + system_.nonZeros(), 0.0);
  for (const Index slot : diagonal_slots_) values[slot] += 1.0;
  const auto subtract = [&](const SparseMatrix& jacobian, const std::vector<Index>& slots,
                            double factor) {
    const Index size = jacobian.cols();
    const double* jacobian_values = jacobian.valuePtr();
    for (Index col = 0; col < size; ++col) {
      const double s_col = scale_[col];
      for (Index k = jacobian.outerIndexPtr()[col]; k < jacobian.outerIndexPtr()[col + 1]; ++k) {
        const double s_pair = scale_[jacobian.innerIndexPtr()[k]] * s_col;
        values[slots[static_cast<std::size_t>(k)]] -= factor * s_pair * jacobian_values[k];
      }
    }
  };
  subtract(dfdv_, dfdv_slots_, h);
  subtract(dfdq_, dfdq_slots_, h * h);
}

StepResult ImplicitEulerIntegrator::step(const OdeSystem& system, double& t, double h,
                                         VectorXd& y) {
  StepResult result;
  result.h_next = h;
  result.accepted = false;
  last_solve_ = LinearSolveReport{};

  // Refuse systems the scheme is not defined on.
  result.status = check_second_order_split(name(), system, y);
  if (!result.status.is_ok()) return result;
  const Index p = system.position_size;
  if (!system.linearisation) {
    result.status = Status::fatal(
        "implicit_euler needs the force and its Jacobians df/dq, df/dv "
        "(OdeSystem::linearisation), which this system does not provide; "
        "use an explicit method such as rk4 for it");
    return result;
  }
  if (system.inverse_mass.size() != p) {
    result.status = Status::fatal("implicit_euler needs OdeSystem::inverse_mass of size position_size = " +
                                  std::to_string(p) + " (got " +
                                  std::to_string(system.inverse_mass.size()) + ")");
    return result;
  }

  // Size the buffers once per state size; a new size drops the warm start.
  if (z_.size() != p) {
    for (VectorXd* buffer : {&force_, &scale_, &stiff_v_, &rhs_, &guess_, &residual_, &z_trial_}) {
      buffer->resize(p);
    }
    z_ = VectorXd::Zero(p);
  }

  // The one linearisation: f0, K and D at the start of the step.
  result.status = system.linearisation(t, y, force_, dfdq_, dfdv_);
  ++result.rhs_evaluations;
  if (!result.status.is_ok()) return result;
  if (force_.size() != p || dfdq_.rows() != p || dfdq_.cols() != p || dfdv_.rows() != p ||
      dfdv_.cols() != p) {
    result.status = Status::fatal("implicit_euler: the linearisation returned a force or Jacobian "
                                  "whose size is not position_size = " + std::to_string(p));
    return result;
  }
  dfdq_.makeCompressed();
  dfdv_.makeCompressed();

  // A = I - h S D S - h^2 S K S, reusing its storage while the patterns stay.
  const auto q0 = y.head(p);
  const auto v0 = y.tail(p);
  scale_ = system.inverse_mass.cwiseSqrt();
  last_solve_.pattern_rebuilt = system_.rows() != p ||
                                !has_pattern(dfdv_, dfdv_outer_, dfdv_inner_) ||
                                !has_pattern(dfdq_, dfdq_outer_, dfdq_inner_);
  if (last_solve_.pattern_rebuilt) rebuild_system_matrix(p);
  fill_system_matrix(h);

  // b = h S (f0 + h K v0).
  stiff_v_.noalias() = dfdq_ * v0;
  rhs_ = h * scale_.cwiseProduct(force_ + h * stiff_v_);
  const double rhs_max = rhs_.cwiseAbs().maxCoeff();
  if (!std::isfinite(rhs_max)) {
    result.status = Status::recoverable(
        "implicit_euler: non-finite force or Jacobian at t = " + format_number(t, 3) +
        " s; the state may be diverging or two particles may have met under an unsoftened interaction");
    return result;
  }

  if (rhs_max == 0.0) {
    // b = 0 (at rest in equilibrium): z = 0 exactly, no solve.
    z_trial_.setZero();
  } else {
    // Scale b by a power of two (exact) to |b|_max in [0.5, 1): CG's stopping
    // test and its norms then neither underflow nor overflow however small or
    // large the forces are. CAUTION: unscaled, Eigen's CG gives up without
    // iterating once |b|^2 < DBL_MIN (its threshold max(tol^2 |b|^2, DBL_MIN) then
    // exceeds |b|^2, and it reports a relative residual of 1); the decaying
    // oscillator of the tests gets there within 10^4 steps at omega h >= 1.
    int exponent = 0;
    std::frexp(rhs_max, &exponent);
    const auto scale_by = [](int power) { return [power](double x) { return std::ldexp(x, power); }; };
    rhs_ = rhs_.unaryExpr(scale_by(-exponent));
    last_solve_.rhs_norm = std::ldexp(rhs_.norm(), exponent);

    // Warm start from the previous z when it beats z = 0 (|b - A z| < |b|); in
    // heavily damped motion dv can flip from step to step, and a worse start
    // only costs iterations. It then also satisfies |z| <= 2 |b| (lambda_min(A) >= 1).
    guess_ = z_.unaryExpr(scale_by(-exponent));
    residual_.noalias() = system_ * guess_;
    residual_ = rhs_ - residual_;
    const double start_residual = residual_.squaredNorm();
    const double rhs_squared = rhs_.squaredNorm();
    const bool warm = start_residual < rhs_squared;
    if (!warm) guess_.setZero();
    const double tolerance = settings_.cg_tolerance;
    const bool solved_by_guess = warm && start_residual < tolerance * tolerance * rhs_squared;

    // Conjugate gradients.
    const Index max_iterations =
        settings_.cg_max_iterations > 0 ? settings_.cg_max_iterations : 4 * p + 1000;
    solver_.setTolerance(tolerance);
    solver_.setMaxIterations(max_iterations);
    solver_.compute(system_);
    z_trial_ = solver_.solveWithGuess(rhs_, guess_);
    // Eigen does not count the iteration in which it meets the tolerance: count
    // it, so that iterations = matrix-vector products in the loop.
    const bool converged = solver_.info() == Eigen::Success;
    last_solve_.iterations = solver_.iterations() + (converged && !solved_by_guess ? 1 : 0);
    last_solve_.relative_residual = solver_.error();
    if (!converged) {
      result.status = Status::recoverable(
          "implicit_euler: conjugate gradients did not converge: relative residual " +
          format_number(solver_.error(), 3) + " after " + std::to_string(last_solve_.iterations) +
          " iterations (tolerance " + format_number(settings_.cg_tolerance, 3) + ", cap " +
          std::to_string(max_iterations) + ", " + std::to_string(p) +
          " unknowns) at t = " + format_number(t, 3) +
          " s; the force Jacobians may not be negative semidefinite; try a smaller dt");
      return result;
    }
    z_trial_ = z_trial_.unaryExpr(scale_by(exponent));
  }

  // Commit: v1 = v0 + S z, q1 = q0 + h v1; keep z as the next warm start.
  y.tail(p) = v0 + scale_.cwiseProduct(z_trial_);
  y.head(p) = q0 + h * y.tail(p);
  z_.swap(z_trial_);
  t += h;
  result.accepted = true;
  result.h_taken = h;
  return result;
}

namespace {
constexpr double kImplicitEulerInternalsTag = 3.0;  ///< InternalsArchive tag of implicit Euler
}  // namespace

void ImplicitEulerIntegrator::save_internals(InternalsArchive& archive) const {
  archive.put(kImplicitEulerInternalsTag);
  archive.put(z_);
}

void ImplicitEulerIntegrator::restore_internals(InternalsArchive& archive) {
  archive.expect(kImplicitEulerInternalsTag, "implicit_euler");
  archive.get(z_);
  // step() sizes its buffers only when z_ has the wrong size: size them here.
  for (VectorXd* buffer : {&force_, &scale_, &stiff_v_, &rhs_, &guess_, &residual_, &z_trial_}) {
    buffer->resize(z_.size());
  }
}

}  // namespace physim::integrators
