# expect: 10:31 constraints[0].between: give either `between` (two particles) or `particle` and `point`, n
# schema: reject
# a rod given both as between and as particle and point
duration: 1.0
gravity: [0, 0, -9.81]
particles:
  - {name: bob, position: [1, 0, 0]}
  - {name: two, position: [2, 0, 0]}
constraints:
  - {type: distance, between: [bob, two], point: [0, 0, 0]}
