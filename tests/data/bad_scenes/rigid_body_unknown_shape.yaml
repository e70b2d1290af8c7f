# expect: 6:13 rigid_bodies[0].shape: unknown shape 'cube'
# schema: reject
# cube is a box
duration: 1.0
rigid_bodies:
  - {shape: cube, size: [1, 1, 1], mass: 1, position: [0, 0, 1]}
