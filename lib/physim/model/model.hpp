#pragma once
/// Model: what the scene fixed. Built once by scene::build_model(); const afterwards.
/// Hot arrays (structure-of-arrays) are kept apart from cold data (names).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "physim/constraints/constraint_set.hpp"
#include "physim/core/types.hpp"
#include "physim/state/state.hpp"

namespace physim {

/// Particle parameters, one entry per particle.
struct ParticleSet {
  std::vector<double> mass;      ///< [kg] > 0
  std::vector<double> inv_mass;  ///< [1/kg]; 0 would mean pinned (not produced yet)
  std::vector<double> radius;    ///< [m] >= 0
  std::vector<double> charge;    ///< [C]
  Index size() const { return static_cast<Index>(mass.size()); }
};

/// Springs with dampers, structure-of-arrays (warp's spring arrays).
struct SpringSet {
  std::vector<int> i;               ///< first particle
  std::vector<int> j;               ///< second particle
  std::vector<double> rest_length;  ///< r [m]
  std::vector<double> stiffness;    ///< ks [N/m]
  std::vector<double> damping;      ///< kd [N s/m]
  Index size() const { return static_cast<Index>(i.size()); }
};

/// Inverse-square all-pairs law U = c s_i s_j / sqrt(r^2 + eps^2), where s is the
/// mass (gravitation, c = -G) or the charge (Coulomb, c = k).
struct PairLaw {
  double coupling = 0.0;   ///< c [J m / s_unit^2]
  double softening = 0.0;  ///< eps [m]
};

struct Model {
  StateLayout layout;
  ParticleSet particles;
  SpringSet springs;
  Vec3 gravity = Vec3::Zero();  ///< [m/s^2]
  bool has_gravity = false;
  double drag = 0.0;            ///< nu [N s/m]
  std::optional<PairLaw> gravitation;  ///< coupling = -G
  std::optional<PairLaw> coulomb;      ///< coupling = k
  constraints::ConstraintSet constraints;  ///< empty: no constraint solve

  // Cold data.
  std::vector<std::string> particle_names;
  std::vector<std::array<int, 3>> triangles;  ///< surface of generated cloth, for output

  Index particle_count() const { return layout.particle_count; }
};

}  // namespace physim
