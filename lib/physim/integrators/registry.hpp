#pragma once
/// Integrators by name (REBOUND's reb_integrator table). The scene schema's
/// `solver.integrator` enum lists the same names; a test checks they agree.
#include <memory>
#include <span>
#include <string_view>

#include "physim/integrators/integrator.hpp"

namespace physim::integrators {

/// What a method needs from the system, whether it takes each part of a scene, and
/// how it is built. Rows are written with designated initializers; every
/// capability defaults to the safe answer ("not supported"), so a row that
/// forgets one makes the loader refuse the scene, never silently skip a part.
struct IntegratorInfo {
  std::string_view name;
  int order = 0;
  std::string_view summary;  ///< one line for `physim integrators` and the README
  std::unique_ptr<Integrator> (*make)() = nullptr;

  // What it integrates.
  bool symplectic = false;      ///< needs OdeSystem::position_size > 0 (the [q | v] split)
  bool implicit = false;        ///< needs OdeSystem::linearisation
  /// Position-based (pbd, xpbd): springs become constraints projected by pbd/,
  /// bound by the Simulator; not a method for general ODEs (tests and study skip it).
  bool position_based = false;
  bool compliant = false;       ///< position-based with compliance (XPBD), not plain PBD

  // Step-size control.
  bool embedded = false;        ///< has an embedded error estimate (adaptive: embedded)
  int error_order = 0;          ///< order q of the error estimate (it scales as h^(q+1)): the
                                ///< embedded solution's order; 7 for dop853's combined estimator
  bool dense_output = false;    ///< samples come from an interpolant, steps are not clipped
  bool step_doubling = false;   ///< may be wrapped by step doubling (adaptive: doubling)

  // The parts of a scene it takes (the loader refuses the others).
  bool collisions = false;      ///< particle contacts: events, penalty or projection
  bool constraints = false;     ///< Lagrange-multiplier constraints (constraints:)
  bool rigid_bodies = false;    ///< rigid_bodies: (their state is [x | q | P | L], not [q | v])
  bool fused_step = false;      ///< a whole-step fused pass for the force kinds that allow it

  /// State-sized vectors it keeps (stages, scratch, dense output, caches), for the
  /// memory estimate (sim/resources.cpp).
  int state_vectors = 32;
};

/// Every registered integrator, in a fixed documented order.
std::span<const IntegratorInfo> registry();

/// The entry named `name`, or nullptr.
const IntegratorInfo* find_integrator(std::string_view name);

/// The entry named `name`. @throws std::invalid_argument for an unknown name.
const IntegratorInfo& integrator_info(std::string_view name);

/// A new instance of `name`. @throws std::invalid_argument for an unknown name.
std::unique_ptr<Integrator> make_integrator(std::string_view name);

}  // namespace physim::integrators
