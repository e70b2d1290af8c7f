# expect: 8:1 joints: solver.constraint_projection does not handle joints (it projects particle positions only)
# schema: accept
# joints with the particle-only constraint projection
duration: 1.0
solver: {constraint_projection: true}
rigid_bodies:
  - {name: door, shape: box, size: [0.8, 0.05, 2.0], mass: 20.0, position: [0.4, 0, 1.0]}
joints:
  - {type: hinge, bodies: [door, world], anchor: [0, 0, 1], axis: [0, 0, 1]}
