# expect: 7:93 fluids[0].method: a pbf fluid is moved by the position-based step
# schema: accept
# pbf runs inside the position-based step: dopri5 cannot take it
duration: 1.0
solver: {integrator: dopri5}
fluids:
  - {name: water, block: {corner: [0, 0, 0], size: [0.1, 0.1, 0.1]}, spacing: 0.02, method: pbf}
