# expect: 9:60 constraints[0].normal: must not be the zero vector
# schema: reject
# a plane whose normal is the zero vector
duration: 1.0
gravity: [0, 0, -9.81]
particles:
  - {name: bob, position: [1, 0, 0]}
constraints:
  - {type: plane, particle: bob, point: [0, 0, 0], normal: [0, 0.0, 0]}
