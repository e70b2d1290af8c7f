# yaml-language-server: $schema=../schemas/scene.schema.json
# The finite-element jelly of jelly_fem.yaml under xpbd: the same 0.3 m cube
# (4 x 4 x 4 cells of 5 tetrahedra, E = 2e4 Pa, nu = 0.4) dropped from 0.5 m,
# each element projected as Macklin & Mueller's deviatoric and hydrostatic
# Neo-Hookean constraints, the floor as a contact constraint (restitution 0,
# friction 0.5). It lands at about 0.32 s, squashes and wobbles; the
# position-based step damps the wobble itself (no damping key under xpbd):
# 117 J of kinetic energy at impact, 9 J left at 1 s.
name: jelly_xpbd
duration: 1.0
solver: {integrator: xpbd, dt: 2.0833333333333333e-3, substeps: 4, iterations: 4}
output: {rate: 60}
gravity: [0, 0, -9.81]
planes:
  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.0, friction: 0.5}
solid:
  - name: jelly
    lattice: {corner: [-0.15, -0.15, 0.5], size: [0.3, 0.3, 0.3], resolution: [4, 4, 4], tets_per_cell: 5}
    density: 1000.0
    material: {model: neo_hookean, young: 2.0e4, poisson: 0.4}
