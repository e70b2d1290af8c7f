# expect: 8:5 rigid_bodies[0]: rigid body 'crate' starts inside planes[0]
# schema: accept
# a crate whose lower half is below the floor
duration: 1.0
planes:
  - {point: [0, 0, 0], normal: [0, 0, 1]}
rigid_bodies:
  - {name: crate, shape: box, size: [1, 1, 1], mass: 1, position: [0, 0, 0.25]}
