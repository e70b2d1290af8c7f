# expect: 6:68 cloth[0].resolution[1]: must be between 2 and 4096 (got 1)
# schema: reject
# a sheet needs two particles along each axis
duration: 1.0
cloth:
  - {name: sheet, corner: [0, 0, 1], size: [1, 1], resolution: [8, 1], stiffness: {stretch: 1.0e3}}
