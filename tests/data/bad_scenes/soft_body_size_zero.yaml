# expect: 6:50 soft_body[0].size[1]: must be > 0 (got 0)
# schema: reject
# a box lattice needs three positive edge lengths
duration: 1.0
soft_body:
  - {name: jelly, corner: [0, 0, 1], size: [0.5, 0, 0.5], resolution: [4, 4, 4], stiffness: {structural: 1.0e3}}
