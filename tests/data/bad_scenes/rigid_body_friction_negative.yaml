# expect: 6:81 rigid_bodies[0].friction: must be >= 0 (got -0.2)
# schema: reject
# a negative friction coefficient
duration: 1.0
rigid_bodies:
  - {name: a, shape: sphere, size: 0.1, mass: 1, position: [0, 0, 1], friction: -0.2}
