# expect: 9:27 joints[0].bodies[0]: world must be the second of `bodies`
# schema: accept
# the world as the first body
duration: 1.0
rigid_bodies:
  - {name: door, shape: box, size: [0.8, 0.05, 2.0], mass: 20.0, position: [0.4, 0, 1.0]}
  - {name: frame, shape: box, size: [0.1, 0.1, 2.0], mass: 5.0, position: [-0.1, 0, 1.0]}
joints:
  - {type: ball, bodies: [world, door], anchor: [0, 0, 1]}
