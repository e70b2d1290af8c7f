# expect: 7:58 fluids[0].block.size[1]: must be > 0
# schema: reject
# a fluid block of zero size holds no particle
duration: 1.0
solver: {integrator: pbd, dt: 0.01}
fluids:
  - {name: water, block: {corner: [0, 0, 0], size: [0.1, 0, 0.1]}, spacing: 0.01}
