# expect: 5:1 rigid_bodies: 'rigid_bodies' is not supported by this version of physim
# schema: reject
# a key DESIGN.md plans but this build lacks
duration: 1.0
rigid_bodies:
  - {name: crate, shape: box, size: [1, 1, 1], mass: 1.0, position: [0, 0, 1]}
