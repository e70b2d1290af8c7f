# expect: 7:79 fluids[0].spacing: must be > 0
# schema: reject
# a fluid's particle spacing must be positive
duration: 1.0
solver: {integrator: pbd, dt: 0.01}
fluids:
  - {name: water, block: {corner: [0, 0, 0], size: [0.1, 0.1, 0.1]}, spacing: 0}
