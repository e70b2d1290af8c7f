# expect: 9:5 constraints[0]: particle 'bob' does not start on the circle: it is 0 m off the wire's plan
# schema: accept
# a bead that does not start on its wire
duration: 1.0
gravity: [0, 0, -9.81]
particles:
  - {name: bob, position: [1, 0, 0]}
constraints:
  - {type: circle, particle: bob, center: [0, 0, 0], axis: [0, 1, 0], radius: 1.1}
