# expect: 7:89 rigid_bodies[0].rolling_friction: rolling_friction is a row of the impulse contact solver, which integrator 'xpbd' does not use
# schema: accept
# rolling friction under xpbd, whose body projector has no rolling rows
duration: 1.0
solver: {integrator: xpbd, dt: 1.0e-3}
rigid_bodies:
  - {name: a, shape: sphere, size: 0.1, mass: 1, position: [0, 0, 1], rolling_friction: 0.01}
