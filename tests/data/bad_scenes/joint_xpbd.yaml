# expect: 9:1 joints: joints are not supported by solver.integrator = xpbd (joints are rows of the constraint solve, which it does not evaluate)
# schema: accept
# joints under a position-based integrator
duration: 1.0
rigid_bodies:
  - {name: door, shape: box, size: [0.8, 0.05, 2.0], mass: 20.0, position: [0.4, 0, 1.0]}
  - {name: frame, shape: box, size: [0.1, 0.1, 2.0], mass: 5.0, position: [-0.1, 0, 1.0]}
solver: {integrator: xpbd, dt: 1.0e-3}
joints:
  - {type: hinge, bodies: [door, world], anchor: [0, 0, 1], axis: [0, 0, 1]}
