# yaml-language-server: $schema=../schemas/scene.schema.json
# Cloth draped over a ball: a 32 x 32 sheet, 1.2 m square, falls from 0.5 m
# onto a fixed ball of radius 0.3 m (a particle sphere) and slides down its
# sides onto a floor. The cloth's particles are points (radius 0); each point
# and the ball form a contact C = |p - c| - 0.3 >= 0 projected with the
# springs (xpbd), with friction 0.4 (collisions.friction), so the sheet
# clings to the top of the ball while its edges fold down.
name: cloth_on_sphere
duration: 3.0
solver: {integrator: xpbd, dt: 2.0e-3, substeps: 4, iterations: 10}
output: {rate: 50}
gravity: [0, 0, -9.81]
collisions: {friction: 0.4, restitution: 0}
planes:
  - {point: [0, 0, -0.3], normal: [0, 0, 1], restitution: 0, friction: 0.6}
particles:
  - {name: ball, position: [0, 0, 0], radius: 0.3, fixed: true}
cloth:
  - name: sheet
    corner: [-0.6, -0.6, 0.5]
    size: [1.2, 1.2]
    resolution: [32, 32]
    mass: 0.5
    stiffness: {stretch: 1.0e4, shear: 1.0e3, bend: 5}
    damping: 0.2
