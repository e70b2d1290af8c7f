#include "scene_warnings.hpp"

#include <cmath>
#include <sstream>

#include "physim/core/format.hpp"
#include "physim/integrators/registry.hpp"

namespace physim::app {

std::vector<std::string> scene_warnings(const scene::SceneDesc& scene, const sim::SimulationSettings& settings) {
  std::vector<std::string> out;
  const bool fixed = settings.control == sim::StepControl::kFixed;

  // Step-control keys that a fixed-step run never reads.
  if (fixed) {
    for (const Diagnostic& key : scene.step_control_keys) {
      std::ostringstream text;
      text << key.file;
      if (key.line > 0) text << ':' << key.line << ':' << key.column;
      text << ": warning: " << key.path << ": ignored: '" << settings.integrator
           << "' takes fixed steps here (solver.adaptive: none)\n  hint: remove it, or set solver.adaptive "
              "(doubling for a fixed-step explicit method, embedded for a pair such as dopri5)";
      out.push_back(text.str());
    }
  }

  // A fixed step rounded down to fit the sample interval.
  if (fixed && scene.solver.dt_given) {
    const sim::TimeGrid grid = sim::make_time_grid(settings);
    if (settings.dt - grid.dt_effective > kDtNoteRelative * settings.dt) {
      out.push_back("physim: note: solver.dt = " + format_number(settings.dt) +
                    " s does not divide the sample interval 1/" + format_number(settings.rate) + " s; using dt = " +
                    format_number(grid.dt_effective) + " s (" + std::to_string(grid.steps_per_interval) +
                    " steps per sample)");
    }
  }
  return out;
}

}  // namespace physim::app
