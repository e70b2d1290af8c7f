#pragma once
/// Integrators by name (REBOUND's reb_integrator table). The scene schema's
/// `solver.integrator` enum lists the same names; a test checks they agree.
#include <memory>
#include <span>
#include <string_view>

#include "physim/integrators/integrator.hpp"

namespace physim::integrators {

struct IntegratorInfo {
  std::string_view name;
  int order;
  bool symplectic;           ///< needs OdeSystem::position_size > 0
  std::string_view summary;  ///< one line for `physim integrators` and the README
  std::unique_ptr<Integrator> (*make)();
  bool embedded = false;     ///< has an embedded error estimate (adaptive: embedded)
  int error_order = 0;       ///< order q of the error estimate (it scales as h^(q+1)): the
                             ///< embedded solution's order; 7 for dop853's combined estimator
  bool dense_output = false; ///< samples come from an interpolant, steps are not clipped
  bool implicit = false;     ///< needs OdeSystem::linearisation
  /// Position-based (pbd, xpbd): springs become constraints projected by pbd/,
  /// bound by the Simulator; not a method for general ODEs (tests and study skip it).
  bool position_based = false;
};

/// Every registered integrator, in a fixed documented order.
std::span<const IntegratorInfo> registry();

/// The entry named `name`, or nullptr.
const IntegratorInfo* find_integrator(std::string_view name);

/// A new instance of `name`. @throws std::invalid_argument for an unknown name.
std::unique_ptr<Integrator> make_integrator(std::string_view name);

}  // namespace physim::integrators
