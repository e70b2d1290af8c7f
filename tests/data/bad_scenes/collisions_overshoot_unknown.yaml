# expect: 7:25 collisions.overshoot: unknown overshoot 'backtrak' (did you mean 'backtrack'?)
# schema: reject
# a misspelt overshoot mode
duration: 1.0
particles:
  - {position: [0, 0, 1]}
collisions: {overshoot: backtrak}
planes: [{point: [0, 0, 0], normal: [0, 0, 1]}]
