#pragma once
/// What `run` and `validate` both say about a scene that loads but will not
/// run quite as written, so that `validate` never calls a scene clean that
/// `run` then warns about.
#include <string>
#include <vector>

#include "physim/scene/scene_desc.hpp"
#include "physim/sim/simulator.hpp"

namespace physim::app {

/// Messages ready for stderr ("FILE:LINE:COL: warning: PATH: ..." or
/// "physim: note: ..."), in a fixed order:
/// - solver.rtol, atol, dt_min, dt_max given to a fixed-step run: ignored;
/// - a fixed step rounded down by more than kDtNoteRelative so that a whole
///   number of steps fits each sample interval.
std::vector<std::string> scene_warnings(const scene::SceneDesc& scene, const sim::SimulationSettings& settings);

/// A fixed step rounded by less than this fraction is not worth a note: with
/// n = ceil((1/rate)/dt) steps per sample the rounding is below 1/n, so this is
/// n >= 20, a step count one step in twenty from the request. The step used is
/// recorded anyway (/parameters@dt, the summary's "dt").
inline constexpr double kDtNoteRelative = 0.05;

}  // namespace physim::app
