# expect: 4:22 solver.integrator: integrator 'verlet' does not support rigid_bodies
# schema: accept
# verlet splits y into [x | v]; a body's state is [x | q | P | L]
solver: {integrator: verlet}
duration: 1.0
rigid_bodies:
  - {shape: sphere, size: 0.1, mass: 1, position: [0, 0, 1]}
