# expect: 9:63 constraints[0].length: must be > 0 (got -1.0)
# schema: reject
# a rod of negative length
duration: 1.0
gravity: [0, 0, -9.81]
particles:
  - {name: bob, position: [1, 0, 0]}
constraints:
  - {type: distance, particle: bob, point: [0, 0, 0], length: -1.0}
