# expect: 7:58 planes[0].friction: must be >= 0 (got -0.3)
# schema: reject
# a negative friction coefficient
duration: 1.0
particles:
  - {position: [0, 0, 1]}
planes: [{point: [0, 0, 0], normal: [0, 0, 1], friction: -0.3}]
