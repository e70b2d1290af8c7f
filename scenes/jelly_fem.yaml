# yaml-language-server: $schema=../schemas/scene.schema.json
# A finite-element jelly: a 0.3 m Neo-Hookean cube (4 x 4 x 4 cells of 5
# tetrahedra, E = 2e4 Pa, nu = 0.4, 1000 kg/m^3, damping beta = 2e-3 s) dropped
# from 0.5 m onto a floor (restitution 0, friction 0.5). It falls freely (its
# centre of mass as a point), lands at about 0.32 s (117 J of kinetic energy),
# squashes and wobbles on the floor; by 1 s 3.6 J of motion is left. rk4 at 1 ms: the element wave speed sqrt((lambda + 2 mu)
# / rho) = 6.5 m/s crosses a cell (7.5 cm) in 11 ms, so the step is stable; the
# floor takes the particles' impacts as events (implicit_euler refuses collisions).
name: jelly_fem
duration: 1.0
solver: {integrator: rk4, dt: 1.0e-3}
output: {rate: 60}
gravity: [0, 0, -9.81]
planes:
  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.0, friction: 0.5}
solid:
  - name: jelly
    lattice: {corner: [-0.15, -0.15, 0.5], size: [0.3, 0.3, 0.3], resolution: [4, 4, 4], tets_per_cell: 5}
    density: 1000.0
    material: {model: neo_hookean, young: 2.0e4, poisson: 0.4, damping: 2.0e-3}
