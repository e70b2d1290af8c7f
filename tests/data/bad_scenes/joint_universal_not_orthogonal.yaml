# expect: 9:71 joints[0].axes: the axes of a universal joint must be orthogonal: their angle is 45 degrees
# schema: accept
# universal joint axes that are not orthogonal
duration: 1.0
rigid_bodies:
  - {name: door, shape: box, size: [0.8, 0.05, 2.0], mass: 20.0, position: [0.4, 0, 1.0]}
  - {name: frame, shape: box, size: [0.1, 0.1, 2.0], mass: 5.0, position: [-0.1, 0, 1.0]}
joints:
  - {type: universal, bodies: [door, frame], anchor: [0, 0, 1], axes: [[1, 0, 0], [1, 1, 0]]}
