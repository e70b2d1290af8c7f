# expect: 7:54 planes[0].axis: axis is given without size
# schema: reject
# an edge direction for a rectangle that has no size
duration: 1.0
particles:
  - {position: [0, 0, 1]}
planes: [{point: [0, 0, 0], normal: [0, 0, 1], axis: [1, 0, 0]}]
