# yaml-language-server: $schema=../schemas/scene.schema.json
# Cloth draped over a rigid ball, two-way: an 8 x 8 sheet of sphere particles
# (particle_radius 0.02 m), 0.5 m square, falls from 0.2 m above a free rigid
# ball (R = 0.15 m, 0.2 kg) resting on the floor. Each particle against the
# ball is a sphere-sphere contact in the body contact solver, with the
# particle as a point mass (inverse mass 1/m, no rotation), so the sheet's
# weight goes through the ball into the floor. rk4 (xpbd takes bodies too:
# scenes/cloth_on_crate_xpbd.yaml); the sheet's particles also collide with the floor
# and with each other (the event pass).
name: cloth_on_ball
duration: 1.5
solver: {integrator: rk4, dt: 1.0e-3}
output: {rate: 50}
gravity: [0, 0, -9.81]
collisions: {friction: 0.5, restitution: 0}
planes:
  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0, friction: 0.6}
rigid_bodies:
  - {name: ball, shape: sphere, size: 0.15, mass: 0.2, position: [0, 0, 0.15], restitution: 0, friction: 0.5}
cloth:
  - name: sheet
    corner: [-0.25, -0.25, 0.5]
    size: [0.5, 0.5]
    resolution: [8, 8]
    mass: 0.2
    stiffness: {stretch: 1000, shear: 100, bend: 1}
    damping: 0.02
    particle_radius: 0.02
