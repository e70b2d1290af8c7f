# expect: 7:58 planes[0].size[1]: must be > 0 (got 0)
# schema: reject
# a rectangle without width
duration: 1.0
particles:
  - {position: [0, 0, 1]}
planes: [{point: [0, 0, 0], normal: [0, 0, 1], size: [1, 0]}]
