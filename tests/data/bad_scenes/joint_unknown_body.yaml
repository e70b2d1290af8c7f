# expect: 9:28 joints[0].bodies[0]: unknown rigid body 'dor' (did you mean 'door'?)
# schema: accept
# a joint names a body that does not exist
duration: 1.0
rigid_bodies:
  - {name: door, shape: box, size: [0.8, 0.05, 2.0], mass: 20.0, position: [0.4, 0, 1.0]}
  - {name: frame, shape: box, size: [0.1, 0.1, 2.0], mass: 5.0, position: [-0.1, 0, 1.0]}
joints:
  - {type: hinge, bodies: [dor, world], anchor: [0, 0, 1], axis: [0, 0, 1]}
