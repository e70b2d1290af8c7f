# expect: 9:60 constraints[0].axis: must not be the zero vector
# schema: reject
# a wire whose axis is the zero vector
duration: 1.0
gravity: [0, 0, -9.81]
particles:
  - {name: bob, position: [1, 0, 0]}
constraints:
  - {type: circle, particle: bob, center: [0, 0, 0], axis: [0, 0, 0], radius: 1.0}
