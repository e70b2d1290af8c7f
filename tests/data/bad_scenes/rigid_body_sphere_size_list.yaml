# expect: 6:27 rigid_bodies[0].size: expected a number
# schema: reject
# a sphere's size is its radius, one number
duration: 1.0
rigid_bodies:
  - {shape: sphere, size: [0.1, 0.1, 0.1], mass: 1, position: [0, 0, 1]}
