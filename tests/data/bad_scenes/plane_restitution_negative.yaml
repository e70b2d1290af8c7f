# expect: 7:61 planes[0].restitution: must be >= 0 (got -0.5)
# schema: reject
# a negative restitution
duration: 1.0
particles:
  - {position: [0, 0, 1]}
planes: [{point: [0, 0, 0], normal: [0, 0, 1], restitution: -0.5}]
