#include "physim/scene/build_model.hpp"

namespace physim::scene {

Model build_model(const SceneDesc& scene) {
  Model model;
  const auto n = static_cast<Index>(scene.particles.size());
  model.layout.particle_count = n;

  // Particles: hot arrays apart from the names.
  for (const ParticleDesc& p : scene.particles) {
    model.particles.mass.push_back(p.mass);
    model.particles.inv_mass.push_back(p.fixed ? 0.0 : 1.0 / p.mass);
    model.particles.radius.push_back(p.radius);
    model.particles.charge.push_back(p.charge);
    model.particle_names.push_back(p.name);
  }

  for (const SpringDesc& s : scene.springs) {
    model.springs.i.push_back(s.a);
    model.springs.j.push_back(s.b);
    model.springs.rest_length.push_back(s.rest_length);
    model.springs.stiffness.push_back(s.stiffness);
    model.springs.damping.push_back(s.damping);
  }

  model.triangles = scene.triangles;

  // Unary forces only when they do something.
  model.gravity = scene.gravity;
  model.has_gravity = !scene.gravity.isZero(0.0);
  model.drag = scene.drag;

  if (scene.gravitation) {
    model.gravitation = PairLaw{-scene.gravitation->G, scene.gravitation->softening};
  }
  if (scene.coulomb) {
    model.coulomb = PairLaw{scene.coulomb->k, scene.coulomb->softening};
  }
  return model;
}

State initial_state(const SceneDesc& scene, const Model& model) {
  State state;
  state.t = 0.0;
  state.y.resize(model.layout.size());
  ParticleView p(model.layout, state.y);
  for (Index i = 0; i < model.particle_count(); ++i) {
    const ParticleDesc& d = scene.particles[static_cast<size_t>(i)];
    p.x.col(i) = d.position;
    p.v.col(i) = d.velocity;
  }
  return state;
}

}  // namespace physim::scene
