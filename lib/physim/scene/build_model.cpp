#include "physim/scene/build_model.hpp"

#include <algorithm>

#include "physim/collision/geometry.hpp"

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

  // The collision pass only with planes or at least two spheres.
  for (const PlaneDesc& p : scene.planes) {
    model.planes.push_back(collision::make_plane(p.point, p.normal, p.restitution, p.friction, p.finite, p.size_u,
                                                 p.size_v, p.axis));
  }
  const auto spheres = std::count_if(scene.particles.begin(), scene.particles.end(),
                                     [](const ParticleDesc& p) { return p.radius > 0.0; });
  if (!model.planes.empty() || spheres >= 2) {
    const CollisionsDesc& c = scene.collisions;
    CollisionModel& collisions = model.collisions.emplace();
    collisions.overshoot = c.project ? Overshoot::kProject : Overshoot::kBacktrack;
    collisions.response = c.penalty ? ContactResponse::kPenalty : ContactResponse::kImpulse;
    collisions.stiffness = c.stiffness;
    collisions.damping = c.damping;
    collisions.resting_speed = c.resting_speed;
    collisions.spheres = spheres >= 2;
    for (const ParticleDesc& p : scene.particles) {
      collisions.restitution.push_back(p.restitution.value_or(c.restitution));
      collisions.friction.push_back(p.friction.value_or(c.friction));
    }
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
