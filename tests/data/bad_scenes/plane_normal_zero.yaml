# expect: 7:37 planes[0].normal: the normal must not be zero
# schema: accept
# a plane without a direction (a schema cannot say |n| > 0)
duration: 1.0
particles:
  - {position: [0, 0, 1]}
planes: [{point: [0, 0, 0], normal: [0, 0, 0]}]
