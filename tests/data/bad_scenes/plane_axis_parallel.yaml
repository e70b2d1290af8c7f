# expect: 7:54 planes[0].axis: the axis must not be zero or parallel to the normal
# schema: accept
# a rectangle edge along the normal
duration: 1.0
particles:
  - {position: [0, 0, 1]}
planes: [{point: [0, 0, 0], normal: [0, 0, 1], axis: [0, 0, 2], size: [1, 1]}]
