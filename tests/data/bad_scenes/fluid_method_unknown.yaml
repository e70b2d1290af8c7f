# expect: 7:93 fluids[0].method: unknown fluid method 'pfb'
# schema: reject
# a misspelt method gets a suggestion
duration: 1.0
solver: {integrator: pbd, dt: 0.01}
fluids:
  - {name: water, block: {corner: [0, 0, 0], size: [0.1, 0.1, 0.1]}, spacing: 0.02, method: pfb}
