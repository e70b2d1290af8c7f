#pragma once
/// What a run writes besides its time series: the provenance of the run
/// (output::RunInfo: scene, overrides, solver settings) and the fixed topology
/// of what it simulates (output::ParticleTopology: names, masses, springs,
/// triangles, bodies), from the loaded scene, its Model and the settings.
#include "physim/model/model.hpp"
#include "physim/output/trajectory_writer.hpp"
#include "physim/scene/scene_desc.hpp"
#include "physim/sim/simulator.hpp"

namespace physim::sim {

/// The step a run reports: dt_effective for fixed steps, the given first step
/// for adaptive ones (0 when the method chose it).
double reported_dt(const SimulationSettings& settings, const TimeGrid& grid);

output::RunInfo run_info(const scene::SceneDesc& scene, const Model& model, const SimulationSettings& settings,
                         const TimeGrid& grid);

output::ParticleTopology particle_topology(const Model& model);

}  // namespace physim::sim
