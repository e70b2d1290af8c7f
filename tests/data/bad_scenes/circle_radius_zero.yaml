# expect: 9:79 constraints[0].radius: must be > 0 (got 0)
# schema: reject
# a wire of radius zero
duration: 1.0
gravity: [0, 0, -9.81]
particles:
  - {name: bob, position: [1, 0, 0]}
constraints:
  - {type: circle, particle: bob, center: [0, 0, 0], axis: [0, 1, 0], radius: 0}
