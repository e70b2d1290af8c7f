# expect: 9:5 joints[0]: a hinge joint needs `axis`
# schema: reject
# a hinge without its axis
duration: 1.0
rigid_bodies:
  - {name: door, shape: box, size: [0.8, 0.05, 2.0], mass: 20.0, position: [0.4, 0, 1.0]}
  - {name: frame, shape: box, size: [0.1, 0.1, 2.0], mass: 5.0, position: [-0.1, 0, 1.0]}
joints:
  - {type: hinge, bodies: [door, frame], anchor: [0, 0, 1]}
