# expect: 6:86 rope[0].pin[0]: unknown pin 'begin'
# schema: reject
# rope pins are start, end or particle numbers
duration: 1.0
rope:
  - {name: r, start: [0, 0, 1], end: [1, 0, 1], segments: 4, stiffness: 1.0e3, pin: [begin]}
