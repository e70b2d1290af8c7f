# expect: 7:61 planes[0].restitution: must be <= 1 (got 1.5)
# schema: reject
# a restitution that would create energy
duration: 1.0
particles:
  - {position: [0, 0, 1]}
planes: [{point: [0, 0, 0], normal: [0, 0, 1], restitution: 1.5}]
