# expect: 9:5 constraints[0]: missing required key 'particle'
# schema: reject
# a wire without its bead
duration: 1.0
gravity: [0, 0, -9.81]
particles:
  - {name: bob, position: [1, 0, 0]}
constraints:
  - {type: circle, center: [0, 0, 0], axis: [0, 1, 0], radius: 1.0}
