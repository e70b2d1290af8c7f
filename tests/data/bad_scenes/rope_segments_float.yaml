# expect: 6:59 rope[0].segments: expected an integer, got a number (2.5)
# schema: reject
# segments counts springs
duration: 1.0
rope:
  - {name: r, start: [0, 0, 1], end: [1, 0, 1], segments: 2.5, stiffness: 1.0e3}
