# expect: 9:39 constraints[0].point: particle 'bob' starts 0.5 m away from the pin's point
# schema: accept
# a pin whose point is not where the particle starts
duration: 1.0
gravity: [0, 0, -9.81]
particles:
  - {name: bob, position: [1, 0, 0]}
constraints:
  - {type: pin, particle: bob, point: [1, 0, 0.5]}
