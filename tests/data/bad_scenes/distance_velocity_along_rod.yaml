# expect: 8:5 constraints[0]: the initial velocity breaks the constraint: it has a component of 0.5 m/s
# schema: accept
# a rod whose end starts moving along it
duration: 1.0
particles:
  - {name: bob, position: [1, 0, 0], velocity: [0.5, 1.0, 0]}
constraints:
  - {type: distance, particle: bob, point: [0, 0, 0]}
