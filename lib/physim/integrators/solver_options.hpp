#pragma once
/// The solver settings of a run (the scene's `solver:` block), each default
/// written once (MuJoCo's mjOption / mj_defaultOption): the scene loader fills
/// them from the file, the simulator runs with them.
#include <array>
#include <limits>
#include <string>
#include <string_view>

namespace physim::integrators {

/// How the step size is chosen (the scene's solver.adaptive).
enum class StepControl {
  kFixed,     ///< none: steps of dt, rounded to land on every sample time
  kDoubling,  ///< doubling: step doubling around a fixed-step explicit method
  kEmbedded,  ///< embedded: the method's embedded error estimate
};

/// Every step control, in the order the scene's solver.adaptive lists them.
inline constexpr std::array kStepControls{StepControl::kFixed, StepControl::kDoubling, StepControl::kEmbedded};

/// The scene's name of a step control: "none", "doubling" or "embedded".
constexpr std::string_view step_control_name(StepControl control) {
  switch (control) {
    case StepControl::kDoubling: return "doubling";
    case StepControl::kEmbedded: return "embedded";
    case StepControl::kFixed: break;
  }
  return "none";
}

struct SolverOptions {
  std::string integrator = "dopri5";  ///< a name from integrators::registry()
  /// Resolved by the loader when the scene does not say: kEmbedded for methods
  /// with an embedded pair, else kFixed.
  StepControl control = StepControl::kFixed;
  double dt = 1.0e-3;              ///< [s] fixed step (> 0), rounded down to divide 1/rate;
                                   ///< adaptive: the first step when dt_given
  bool dt_given = false;           ///< the scene set dt; else the default is rounded silently
                                   ///< and adaptive methods choose their first step (HINIT)
  double rtol = 1.0e-6;            ///< adaptive: relative tolerance (> 0)
  double atol = 1.0e-9;            ///< adaptive: absolute tolerance (>= 0)
  double dt_min = 1.0e-12;         ///< [s] adaptive: a step below this is a numerical failure (> 0)
  double dt_max = std::numeric_limits<double>::infinity();  ///< [s] adaptive: largest step (> 0)
  bool extrapolate = false;        ///< doubling: keep the extrapolated result
  /// Constraint feedback C'' = -k_s C - k_d C' (solver.constraint_feedback).
  double constraint_stiffness = 100.0;  ///< k_s [1/s^2] >= 0
  double constraint_damping = 20.0;     ///< k_d [1/s] >= 0
  bool constraint_projection = false;   ///< project onto C = 0, C' = 0 after each step
  int substeps = 1;                ///< pbd/xpbd: substeps per step (>= 1)
  int iterations = 10;             ///< pbd/xpbd: projection sweeps per substep (>= 1)
  int contact_iterations = 20;     ///< rigid-body contact: velocity sweeps per step (>= 1)
  /// adaptive: consecutive rejections before the run fails (not a scene key).
  int max_consecutive_rejections = 100;
};

}  // namespace physim::integrators
