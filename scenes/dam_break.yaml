# yaml-language-server: $schema=../schemas/scene.schema.json
# Dam break (Martin & Moyce 1952): a water column a = 0.3 m wide and 2a high
# at the left end of a 1.2 m tank collapses under gravity. Position Based
# Fluids (Macklin & Müller 2013) under pbd: 10 x 5 x 20 particles of spacing
# 3 cm, four density passes per substep, walls as planes. The surge front
# reaches the far wall after about 0.6 s; /observables/density_error holds
# the mean and largest compression. Finer: --set fluids[0].spacing=0.015
# (8 times the particles; use a smaller solver.dt with it).
name: dam_break
duration: 1.0
solver: {integrator: pbd, dt: 4.1666666666666666e-3, substeps: 2, iterations: 4}
output: {rate: 30}
gravity: [0, 0, -9.81]
planes:
  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0}
  - {point: [0, 0, 0], normal: [1, 0, 0], restitution: 0}
  - {point: [1.2, 0, 0], normal: [-1, 0, 0], restitution: 0}
  - {point: [0, 0, 0], normal: [0, 1, 0], restitution: 0}
  - {point: [0, 0.15, 0], normal: [0, -1, 0], restitution: 0}
fluids:
  - name: water
    block: {corner: [0, 0, 0], size: [0.3, 0.15, 0.6]}
    spacing: 0.03
    viscosity: 0.01
    vorticity: 0.01
