# yaml-language-server: $schema=../schemas/scene.schema.json
# Newton's cradle: five 0.1 kg balls (r = 5 cm) touching in a row, each hung on a
# stiff 1 m spring from a fixed anchor; the first is released from 30 degrees.
# Elastic impulses pass its momentum through the row: the last ball swings out
# to the same height while the others stay (almost) still, and back.
name: newtons_cradle
duration: 4.0
solver: {integrator: rk4, dt: 1.0e-3}
output: {rate: 60}
gravity: [0, 0, -9.81]
particles:
  - {name: anchor0, position: [0.0, 0, 1], fixed: true}
  - {name: anchor1, position: [0.1, 0, 1], fixed: true}
  - {name: anchor2, position: [0.2, 0, 1], fixed: true}
  - {name: anchor3, position: [0.3, 0, 1], fixed: true}
  - {name: anchor4, position: [0.4, 0, 1], fixed: true}
  - {name: ball0, position: [-0.5, 0, 0.1339745962155614], mass: 0.1, radius: 0.05}
  - {name: ball1, position: [0.1, 0, 0], mass: 0.1, radius: 0.05}
  - {name: ball2, position: [0.2, 0, 0], mass: 0.1, radius: 0.05}
  - {name: ball3, position: [0.3, 0, 0], mass: 0.1, radius: 0.05}
  - {name: ball4, position: [0.4, 0, 0], mass: 0.1, radius: 0.05}
springs:
  - {between: [anchor0, ball0], stiffness: 1.0e4, rest_length: 1.0}
  - {between: [anchor1, ball1], stiffness: 1.0e4, rest_length: 1.0}
  - {between: [anchor2, ball2], stiffness: 1.0e4, rest_length: 1.0}
  - {between: [anchor3, ball3], stiffness: 1.0e4, rest_length: 1.0}
  - {between: [anchor4, ball4], stiffness: 1.0e4, rest_length: 1.0}
collisions: {restitution: 1.0}
