# expect: 7:1 planes: rigid bodies do not collide in this version
# schema: accept
# a crate over a floor it would fall through
duration: 1.0
rigid_bodies:
  - {shape: box, size: [1, 1, 1], mass: 1, position: [0, 0, 1]}
planes:
  - {point: [0, 0, 0], normal: [0, 0, 1]}
