# yaml-language-server: $schema=../schemas/scene.schema.json
# A ball dropped from 1 m onto a floor with restitution 0.8: apexes at 0.8^(2n) m,
# impacts at t1 (1 + 2 (e + ... + e^n)), t1 = sqrt(2 h / g); it comes to rest
# at t1 (1 + e)/(1 - e) = 4.06 s (REFERENCES.md).
name: bouncing_ball
duration: 5.0
solver: {integrator: dopri5, rtol: 1.0e-8, atol: 1.0e-10}
output: {rate: 120}
gravity: [0, 0, -9.81]
particles:
  - {name: ball, position: [0, 0, 1.1], mass: 0.5, radius: 0.1}
planes:
  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.8, friction: 0.3}
collisions: {overshoot: backtrack}
