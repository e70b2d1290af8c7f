# expect: 6:38 rope[0].end: the rope's end is its start
# schema: accept
# a rope between two equal points has no direction
duration: 1.0
rope:
  - {name: r, start: [0, 0, 1], end: [0, 0, 1], segments: 4, stiffness: 1.0e3}
