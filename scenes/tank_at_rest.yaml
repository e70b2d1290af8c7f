# yaml-language-server: $schema=../schemas/scene.schema.json
# A tank of water at rest: 8 x 6 x 10 particles (spacing 3 cm) filling a
# 0.24 x 0.18 m tank to 0.3 m. Position Based Fluids under pbd keep the bulk
# at the rest density 1000 kg/m^3 while the free surface stays flat and the
# particles still (tests/pbd/fluid_test.cpp checks the same at 2 cm). The
# strong XSPH viscosity (0.2) damps the start-up motion of the lattice and
# PBF's iteration noise (a few cm/s remain).
name: tank_at_rest
duration: 1.0
solver: {integrator: pbd, dt: 8.333333333333333e-3, substeps: 4, iterations: 4}
output: {rate: 10}
gravity: [0, 0, -9.81]
planes:
  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0}
  - {point: [0, 0, 0], normal: [1, 0, 0], restitution: 0}
  - {point: [0.24, 0, 0], normal: [-1, 0, 0], restitution: 0}
  - {point: [0, 0, 0], normal: [0, 1, 0], restitution: 0}
  - {point: [0, 0.18, 0], normal: [0, -1, 0], restitution: 0}
fluids:
  - {name: water, block: {corner: [0, 0, 0], size: [0.24, 0.18, 0.3]}, spacing: 0.03, viscosity: 0.2}
