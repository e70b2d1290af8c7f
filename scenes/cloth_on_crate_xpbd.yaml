# yaml-language-server: $schema=../schemas/scene.schema.json
# Cloth draped over a crate with xpbd, two-way: a 16 x 16 sheet of sphere
# particles (particle_radius 0.015 m), 0.8 m square, falls from 0.2 m above a
# free rigid crate (0.4 x 0.4 x 0.3 m, 2 kg) standing on the floor, slightly
# off centre so that it slides down one side. Each particle against the crate
# is a hard contact of the projection (generalized inverse masses of Müller et
# al. 2020, pbd/body_projector.hpp), so the sheet's weight goes through the
# crate into the floor; the sheet's particles also meet the floor and each other.
name: cloth_on_crate_xpbd
duration: 2.0
solver: {integrator: xpbd, dt: 2.0e-3, substeps: 8, iterations: 2}
output: {rate: 50}
gravity: [0, 0, -9.81]
collisions: {friction: 0.4, restitution: 0}
planes:
  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0, friction: 0.6}
rigid_bodies:
  - {name: crate, shape: box, size: [0.4, 0.4, 0.3], mass: 2.0, position: [0, 0, 0.15], friction: 0.5}
cloth:
  - name: sheet
    corner: [-0.35, -0.4, 0.5]
    size: [0.8, 0.8]
    resolution: [16, 16]
    mass: 0.3
    stiffness: {stretch: 2000, shear: 200, bend: 1}
    damping: 0.02
    particle_radius: 0.015
