# yaml-language-server: $schema=../schemas/scene.schema.json
# Ten 0.4 m crates stacked exactly face on face on a floor: the contact solver
# (one warm-started PGS for the floor and the nine box-box manifolds, then
# position iterations) keeps the stack standing still for 10 s.
name: ten_box_stack
duration: 10.0
gravity: [0, 0, -9.81]
solver: {integrator: rk4, dt: 2.0e-3}
output: {rate: 50}
planes:
  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.0, friction: 0.6}
rigid_bodies:
  - {name: crate0, shape: box, size: [0.4, 0.4, 0.4], density: 500.0, position: [0, 0, 0.2], friction: 0.6}
  - {name: crate1, shape: box, size: [0.4, 0.4, 0.4], density: 500.0, position: [0, 0, 0.6], friction: 0.6}
  - {name: crate2, shape: box, size: [0.4, 0.4, 0.4], density: 500.0, position: [0, 0, 1.0], friction: 0.6}
  - {name: crate3, shape: box, size: [0.4, 0.4, 0.4], density: 500.0, position: [0, 0, 1.4], friction: 0.6}
  - {name: crate4, shape: box, size: [0.4, 0.4, 0.4], density: 500.0, position: [0, 0, 1.8], friction: 0.6}
  - {name: crate5, shape: box, size: [0.4, 0.4, 0.4], density: 500.0, position: [0, 0, 2.2], friction: 0.6}
  - {name: crate6, shape: box, size: [0.4, 0.4, 0.4], density: 500.0, position: [0, 0, 2.6], friction: 0.6}
  - {name: crate7, shape: box, size: [0.4, 0.4, 0.4], density: 500.0, position: [0, 0, 3.0], friction: 0.6}
  - {name: crate8, shape: box, size: [0.4, 0.4, 0.4], density: 500.0, position: [0, 0, 3.4], friction: 0.6}
  - {name: crate9, shape: box, size: [0.4, 0.4, 0.4], density: 500.0, position: [0, 0, 3.8], friction: 0.6}
