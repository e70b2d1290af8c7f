# expect: 7:52 fluids[0].block.size: the block is 0.004 m along y, less than half the spacing
# schema: accept
# a block thinner than half the spacing rounds to no particle along that axis
duration: 1.0
solver: {integrator: pbd, dt: 0.01}
fluids:
  - {name: water, block: {corner: [0, 0, 0], size: [0.1, 0.004, 0.1]}, spacing: 0.01}
