# expect: 9:5 constraints[0]: a distance constraint with `particle` needs the fixed end `point`
# schema: reject
# a rod from a particle to nothing
duration: 1.0
gravity: [0, 0, -9.81]
particles:
  - {name: bob, position: [1, 0, 0]}
constraints:
  - {type: distance, particle: bob}
