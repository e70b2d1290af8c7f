# expect: 9:31 constraints[0].between: distance constraint joins particle 'bob' to itself
# schema: reject
# a rod from a particle to itself
duration: 1.0
gravity: [0, 0, -9.81]
particles:
  - {name: bob, position: [1, 0, 0]}
constraints:
  - {type: distance, between: [bob, bob]}
