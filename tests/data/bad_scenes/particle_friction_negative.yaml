# expect: 6:50 particles[0].friction: must be >= 0 (got -1)
# schema: reject
# a negative pair friction
duration: 1.0
particles:
  - {position: [0, 0, 1], radius: 0.1, friction: -1}
  - {position: [1, 0, 1], radius: 0.1}
