# expect: 10:5 constraints[0]: the ends 'bob' and 'two' start at the same position and no length is given
# schema: accept
# a rod between two particles at the same place, without a length
duration: 1.0
gravity: [0, 0, -9.81]
particles:
  - {name: bob, position: [1, 0, 0]}
  - {name: two, position: [1, 0, 0]}
constraints:
  - {type: distance, between: [bob, two]}
