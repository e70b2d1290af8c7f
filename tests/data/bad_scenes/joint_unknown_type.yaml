# expect: 9:12 joints[0].type: unknown joint type 'hing' (did you mean 'hinge'?)
# schema: reject
# an unknown joint type
duration: 1.0
rigid_bodies:
  - {name: door, shape: box, size: [0.8, 0.05, 2.0], mass: 20.0, position: [0.4, 0, 1.0]}
  - {name: frame, shape: box, size: [0.1, 0.1, 2.0], mass: 5.0, position: [-0.1, 0, 1.0]}
joints:
  - {type: hing, bodies: [door, world], anchor: [0, 0, 1], axis: [0, 0, 1]}
