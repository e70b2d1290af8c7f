# expect: 8:5 constraints[0]: the initial velocity breaks the pin
# schema: accept
# the pinned corner starts moving: the body spins about its centre
duration: 1.0
rigid_bodies:
  - {name: crate, shape: box, size: [1, 1, 1], mass: 1, position: [0, 0, 0], angular_velocity: [0, 0, 1]}
constraints:
  - {type: pin, particle: {body: crate, anchor: [0.5, 0.5, 0.5]}}
