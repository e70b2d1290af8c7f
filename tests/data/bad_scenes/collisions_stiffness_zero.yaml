# expect: 7:44 collisions.stiffness: must be > 0 (got 0)
# schema: reject
# a penalty spring without stiffness
duration: 1.0
particles:
  - {position: [0, 0, 1]}
collisions: {response: penalty, stiffness: 0}
planes: [{point: [0, 0, 0], normal: [0, 0, 1]}]
