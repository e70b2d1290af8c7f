# expect: 8:12 fluids[0].name: particle 'water[0]' starts inside planes[0]
# schema: accept
# policy: a fluid particle starting behind a plane is refused (the block is not clipped)
duration: 1.0
solver: {integrator: pbd, dt: 0.01}
planes: [{point: [0, 0, 0.05], normal: [0, 0, 1]}]
fluids:
  - {name: water, block: {corner: [0, 0, 0], size: [0.1, 0.1, 0.1]}, spacing: 0.02}
