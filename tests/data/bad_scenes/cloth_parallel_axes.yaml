# expect: 11:11 cloth[0].axes: the two axes are parallel
# schema: accept
# the two grid directions must span a plane
duration: 1.0
cloth:
  - name: sheet
    corner: [0, 0, 1]
    size: [1, 1]
    resolution: [8, 8]
    stiffness: {stretch: 1.0e3}
    axes: [[1, 0, 0], [-2, 0, 0]]
