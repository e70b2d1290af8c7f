# yaml-language-server: $schema=../schemas/scene.schema.json
# A ball dropped onto a 20-degree incline (a finite 2 m x 1 m rectangle): it
# bounces (e = 0.3), comes to rest on the slope and slides down with Coulomb
# friction, a = g (sin 20 - 0.2 cos 20) = 1.51 m/s^2 (particles do not spin, so
# "rolling" is sliding here), leaves the lower edge, drops onto the floor and
# stops there after v^2 / (2 mu g) of sliding.
name: ball_on_incline
duration: 4.0
solver: {integrator: dopri5, rtol: 1.0e-8, atol: 1.0e-10}
output: {rate: 60}
gravity: [0, 0, -9.81]
particles:
  - {name: ball, position: [-0.7, 0, 1.1], mass: 0.2, radius: 0.05}
planes:
  - {point: [0, 0, 0.6], normal: [0.3420201433256687, 0, 0.9396926207859084], restitution: 0.3,
     friction: 0.2, size: [2.0, 1.0], axis: [0.9396926207859084, 0, -0.3420201433256687]}
  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.3, friction: 0.5}
collisions: {overshoot: backtrack, resting_speed: 1.0e-3}
