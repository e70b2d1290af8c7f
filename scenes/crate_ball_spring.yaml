# yaml-language-server: $schema=../schemas/scene.schema.json
# A crate hanging from a hook by a spring at one top corner, with a ball
# hanging from its opposite bottom corner on a second spring: the crate swings
# and tumbles, the ball bobs; springs attached off the centre of mass turn the
# bodies (torque (p - x) x f).
name: crate_ball_spring
duration: 5.0
gravity: [0, 0, -9.81]
solver: {integrator: dopri5, rtol: 1.0e-7, atol: 1.0e-10}
output: {rate: 60}
particles:
  - {name: hook, position: [0, 0, 3], fixed: true}
rigid_bodies:
  - {name: crate, shape: box, size: [0.6, 0.4, 0.4], density: 200.0, position: [0, 0, 2.2],
     linear_damping: 0.2, angular_damping: 0.02}
  - {name: ball, shape: sphere, size: 0.1, mass: 1.0, position: [0.1, 0.2, 1.3]}
springs:
  - {between: [hook, {body: crate, anchor: [0.3, 0.2, 0.2]}], stiffness: 2000.0, damping: 2.0}
  - {between: [{body: crate, anchor: [-0.3, -0.2, -0.2]}, {body: ball, anchor: [0, 0, 0.1]}], stiffness: 300.0,
     damping: 0.5, rest_length: 0.5}
