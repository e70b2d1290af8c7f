# expect: 8:5 joints[0]: the initial angular velocities break the joint: the bodies turn at [1, 0, 0] rad/s relative to each other about axes the joint locks
# schema: accept
# a hinge whose body starts turning about an axis the hinge locks
duration: 1.0
rigid_bodies:
  - {name: door, shape: box, size: [0.8, 0.05, 2.0], mass: 20.0, position: [0.4, 0, 1.0], angular_velocity: [1, 0, 0]}
joints:
  - {type: hinge, bodies: [door, world], anchor: [0, 0, 1], axis: [0, 0, 1]}
