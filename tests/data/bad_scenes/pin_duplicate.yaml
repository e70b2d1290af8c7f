# expect: 10:27 constraints[1].particle: particle 'bob' is already pinned by constraints[0]
# schema: accept
# two pins on one particle
duration: 1.0
gravity: [0, 0, -9.81]
particles:
  - {name: bob, position: [1, 0, 0]}
constraints:
  - {type: pin, particle: bob}
  - {type: pin, particle: 0}
