# expect: 8:72 joints[0].axis[1]: must be a finite number (got .inf)
# schema: accept
# a slider axis with a non-finite component
duration: 1.0
rigid_bodies:
  - {name: door, shape: box, size: [0.8, 0.05, 2.0], mass: 20.0, position: [0.4, 0, 1.0]}
joints:
  - {type: slider, bodies: [door, world], anchor: [0, 0, 1], axis: [0, .inf, 1]}
