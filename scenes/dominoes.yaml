# yaml-language-server: $schema=../schemas/scene.schema.json
# 12 dominoes (2 x 10 x 20 cm) 12 cm apart on a floor; the first is tipped
# towards the second and the rest follow one after the other.
name: dominoes
duration: 3.0
gravity: [0, 0, -9.81]
solver: {integrator: rk4, dt: 1.0e-3}
output: {rate: 100}
planes:
  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.0, friction: 0.5}
rigid_bodies:
  - {name: domino0, shape: box, size: [0.02, 0.1, 0.2], density: 700.0, position: [0.0, 0, 0.1], friction: 0.4, angular_velocity: [0, 4.0, 0]}
  - {name: domino1, shape: box, size: [0.02, 0.1, 0.2], density: 700.0, position: [0.12, 0, 0.1], friction: 0.4}
  - {name: domino2, shape: box, size: [0.02, 0.1, 0.2], density: 700.0, position: [0.24, 0, 0.1], friction: 0.4}
  - {name: domino3, shape: box, size: [0.02, 0.1, 0.2], density: 700.0, position: [0.36, 0, 0.1], friction: 0.4}
  - {name: domino4, shape: box, size: [0.02, 0.1, 0.2], density: 700.0, position: [0.48, 0, 0.1], friction: 0.4}
  - {name: domino5, shape: box, size: [0.02, 0.1, 0.2], density: 700.0, position: [0.6, 0, 0.1], friction: 0.4}
  - {name: domino6, shape: box, size: [0.02, 0.1, 0.2], density: 700.0, position: [0.72, 0, 0.1], friction: 0.4}
  - {name: domino7, shape: box, size: [0.02, 0.1, 0.2], density: 700.0, position: [0.84, 0, 0.1], friction: 0.4}
  - {name: domino8, shape: box, size: [0.02, 0.1, 0.2], density: 700.0, position: [0.96, 0, 0.1], friction: 0.4}
  - {name: domino9, shape: box, size: [0.02, 0.1, 0.2], density: 700.0, position: [1.08, 0, 0.1], friction: 0.4}
  - {name: domino10, shape: box, size: [0.02, 0.1, 0.2], density: 700.0, position: [1.2, 0, 0.1], friction: 0.4}
  - {name: domino11, shape: box, size: [0.02, 0.1, 0.2], density: 700.0, position: [1.32, 0, 0.1], friction: 0.4}
