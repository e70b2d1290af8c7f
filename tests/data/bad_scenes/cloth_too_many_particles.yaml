# expect: 6:64 cloth[0].resolution: makes 16777216 particles, more than 4194304
# schema: accept
# each axis is within 4096, but one generator makes at most 2^22 particles
duration: 1.0
cloth:
  - {name: sheet, corner: [0, 0, 1], size: [1, 1], resolution: [4096, 4096], stiffness: {stretch: 1.0e3}}
