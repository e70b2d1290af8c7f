# expect: 6:28 rigid_bodies[0].size[1]: must be > 0
# schema: reject
# a box with a zero edge has no volume
duration: 1.0
rigid_bodies:
  - {shape: box, size: [1, 0, 1], mass: 1, position: [0, 0, 1]}
