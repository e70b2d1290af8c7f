# expect: 9:60 joints[0].axis: a ball joint has no `axis`
# schema: reject
# an axis given to a ball joint
duration: 1.0
rigid_bodies:
  - {name: door, shape: box, size: [0.8, 0.05, 2.0], mass: 20.0, position: [0.4, 0, 1.0]}
  - {name: frame, shape: box, size: [0.1, 0.1, 2.0], mass: 5.0, position: [-0.1, 0, 1.0]}
joints:
  - {type: ball, bodies: [door, frame], anchor: [0, 0, 1], axis: [0, 0, 1]}
