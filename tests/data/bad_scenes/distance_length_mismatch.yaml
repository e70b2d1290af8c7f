# expect: 9:63 constraints[0].length: the ends 'bob' and the point start 1 m apart, not length = 1.5 m
# schema: accept
# a rod whose length is not the initial distance
duration: 1.0
gravity: [0, 0, -9.81]
particles:
  - {name: bob, position: [1, 0, 0]}
constraints:
  - {type: distance, particle: bob, point: [0, 0, 0], length: 1.5}
