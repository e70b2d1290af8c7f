#include "physim/scene/scene_keys.hpp"

namespace physim::scene {

namespace {

constexpr KeySpec kSolverSpecs[] = {
    {"integrator", KeyShape::kValue, nullptr, false, true,
     "a registered integrator name (physim integrators), default dopri5", "integrator: dopri5"},
    {"dt", KeyShape::kValue, nullptr, false, true,
     "the fixed step, or the first step of an adaptive method [s], > 0, default 1.0e-3 "
     "(adaptive: chosen by Hairer's starting-step algorithm)",
     "dt: 1.0e-3"},
    {"adaptive", KeyShape::kValue, nullptr, false, true,
     "step-size control: none, doubling or embedded; default embedded for methods with an "
     "embedded pair, none otherwise",
     "adaptive: embedded"},
    {"rtol", KeyShape::kValue, nullptr, false, true,
     "the relative error tolerance per step, > 0, default 1.0e-6", "rtol: 1.0e-6"},
    {"atol", KeyShape::kValue, nullptr, false, true,
     "the absolute error tolerance per step, >= 0, default 1.0e-9", "atol: 1.0e-9"},
    {"dt_min", KeyShape::kValue, nullptr, false, true,
     "the smallest step before an adaptive run fails [s], > 0, default 1.0e-12",
     "dt_min: 1.0e-12"},
    {"dt_max", KeyShape::kValue, nullptr, false, true,
     "the largest step of an adaptive method [s], > 0, default unlimited", "dt_max: 0.01"},
    {"extrapolate", KeyShape::kValue, nullptr, false, true,
     "with adaptive: doubling, keep the Richardson-extrapolated result, default false",
     "extrapolate: true"},
    {"substeps", KeyShape::kValue, nullptr, false, true,
     "pbd and xpbd only: substeps per step of dt, an integer from 1 to 10000, default 1",
     "substeps: 10"},
    {"iterations", KeyShape::kValue, nullptr, false, true,
     "pbd and xpbd only: constraint projection sweeps per substep, an integer from 1 to 10000, "
     "default 10",
     "iterations: 10"},
};

constexpr KeySpec kOutputSpecs[] = {
    {"path", KeyShape::kValue, nullptr, false, true,
     "the HDF5 file to write, a non-empty string, default <scene stem>.h5", "path: out.h5"},
    {"rate", KeyShape::kValue, nullptr, false, true,
     "samples per simulated second [Hz], > 0, default 60", "rate: 60"},
    {"frames", KeyShape::kValue, nullptr, false, false, "", ""},
};

constexpr KeySpec kParticleSpecs[] = {
    {"name", KeyShape::kValue, nullptr, false, true,
     "a unique non-empty string, default p<index>", "name: ball"},
    {"position", KeyShape::kValue, nullptr, true, true, "the initial position [m], 3 numbers",
     "position: [0.0, 0.0, 1.0]"},
    {"velocity", KeyShape::kValue, nullptr, false, true,
     "the initial velocity [m/s], 3 numbers, default [0, 0, 0]", "velocity: [0.0, 0.0, 0.0]"},
    {"mass", KeyShape::kValue, nullptr, false, true, "the mass [kg], > 0, default 1",
     "mass: 1.0"},
    {"radius", KeyShape::kValue, nullptr, false, true,
     "the radius [m], >= 0, default 0 (a point)", "radius: 0.05"},
    {"charge", KeyShape::kValue, nullptr, false, true, "the electric charge [C], default 0",
     "charge: 1.0e-6"},
    {"fixed", KeyShape::kValue, nullptr, false, true,
     "true to hold the particle still (infinite mass), default false", "fixed: true"},
};

constexpr KeySpec kSpringSpecs[] = {
    {"between", KeyShape::kValue, nullptr, true, true,
     "the two particles, each a name or a 0-based index", "between: [a, b]"},
    {"stiffness", KeyShape::kValue, nullptr, true, true, "the stiffness ks [N/m], >= 0",
     "stiffness: 100.0"},
    {"damping", KeyShape::kValue, nullptr, false, true,
     "the damping kd [N s/m], >= 0, default 0", "damping: 0.5"},
    {"rest_length", KeyShape::kValue, nullptr, false, true,
     "the rest length [m], >= 0, default the initial distance of the two particles",
     "rest_length: 1.0"},
};

constexpr KeySpec kTypeSpec = {"type", KeyShape::kValue, nullptr, true, true,
                               "the interaction type: gravitation or coulomb",
                               "type: gravitation"};
constexpr KeySpec kSofteningSpec = {
    "softening", KeyShape::kValue, nullptr, false, true,
    "the Plummer softening length eps [m], >= 0, default 0", "softening: 0.01"};
constexpr KeySpec kGSpec = {"G", KeyShape::kValue, nullptr, false, true,
                            "the gravitational constant [m^3 kg^-1 s^-2], > 0, default 6.674e-11",
                            "G: 6.674e-11"};
constexpr KeySpec kKSpec = {"k", KeyShape::kValue, nullptr, false, true,
                            "the Coulomb constant [N m^2 C^-2], > 0, default 8.9875517923e9",
                            "k: 8.9875517923e+9"};

constexpr KeySpec kGravitationSpecs[] = {kTypeSpec, kGSpec, kSofteningSpec};
constexpr KeySpec kCoulombSpecs[] = {kTypeSpec, kKSpec, kSofteningSpec};
constexpr KeySpec kInteractionSpecs[] = {kTypeSpec, kGSpec, kKSpec, kSofteningSpec};

}  // namespace

const KeyTable kSolverKeys{"in solver", kSolverSpecs};
const KeyTable kOutputKeys{"in output", kOutputSpecs};
const KeyTable kParticleKeys{"in a particle", kParticleSpecs};
const KeyTable kSpringKeys{"in a spring", kSpringSpecs};
const KeyTable kGravitationKeys{"in a gravitation interaction", kGravitationSpecs};
const KeyTable kCoulombKeys{"in a coulomb interaction", kCoulombSpecs};
const KeyTable kInteractionKeys{"in an interaction", kInteractionSpecs};

namespace {

const KeySpec kSceneSpecs[] = {
    {"name", KeyShape::kValue, nullptr, false, true,
     "the scene name, a non-empty string, default the file stem", "name: demo"},
    {"duration", KeyShape::kValue, nullptr, true, true, "the simulated time [s], > 0",
     "duration: 4.0"},
    {"solver", KeyShape::kMapping, &kSolverKeys, false, true,
     "a mapping with integrator and dt", "solver: {integrator: rk4, dt: 1.0e-3}"},
    {"output", KeyShape::kMapping, &kOutputKeys, false, true, "a mapping with path and rate",
     "output: {path: demo.h5, rate: 60}"},
    {"gravity", KeyShape::kValue, nullptr, false, true,
     "the uniform gravity field [m/s^2], 3 numbers, default [0, 0, 0]",
     "gravity: [0.0, 0.0, -9.81]"},
    {"drag", KeyShape::kValue, nullptr, false, true,
     "the viscous drag coefficient nu [N s/m], >= 0, default 0", "drag: 0.1"},
    {"particles", KeyShape::kList, &kParticleKeys, false, true, "a list of particles",
     "particles: [{name: a, position: [0, 0, 1]}]"},
    {"springs", KeyShape::kList, &kSpringKeys, false, true, "a list of springs",
     "springs: [{between: [a, b], stiffness: 100.0}]"},
    {"interactions", KeyShape::kList, &kInteractionKeys, false, true,
     "a list of all-pairs interactions", "interactions: [{type: gravitation}]"},
    {"planes", KeyShape::kValue, nullptr, false, false, "", ""},
    {"constraints", KeyShape::kValue, nullptr, false, false, "", ""},
    {"rigid_bodies", KeyShape::kValue, nullptr, false, false, "", ""},
    {"collisions", KeyShape::kValue, nullptr, false, false, "", ""},
    {"cloth", KeyShape::kList, &kClothKeys, false, true, "a list of cloth generators",
     "cloth: [{name: sheet, corner: [0, 0, 1], size: [1, 1], resolution: [8, 8], "
     "stiffness: {stretch: 1.0e4}}]"},
    {"rope", KeyShape::kList, &kRopeKeys, false, true, "a list of rope generators",
     "rope: [{name: rope, start: [0, 0, 1], end: [1, 0, 1], segments: 10, stiffness: 1.0e4}]"},
    {"soft_body", KeyShape::kList, &kSoftBodyKeys, false, true, "a list of soft_body generators",
     "soft_body: [{name: jelly, corner: [0, 0, 1], size: [0.5, 0.5, 0.5], resolution: [4, 4, 4], "
     "stiffness: {structural: 1.0e3}}]"},
};

}  // namespace

const KeyTable kSceneKeys{"at the top level", kSceneSpecs};

const KeySpec* KeyTable::find(std::string_view name) const {
  for (const KeySpec& spec : keys) {
    if (spec.name == name) return &spec;
  }
  return nullptr;
}

std::vector<std::string_view> KeyTable::supported_names() const {
  std::vector<std::string_view> names;
  for (const KeySpec& spec : keys) {
    if (spec.supported) names.push_back(spec.name);
  }
  return names;
}

const KeyTable& interaction_keys(std::string_view type) {
  if (type == "gravitation") return kGravitationKeys;
  if (type == "coulomb") return kCoulombKeys;
  return kInteractionKeys;
}

}  // namespace physim::scene
