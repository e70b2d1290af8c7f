# expect: 8:5 constraints[0]: particle 'bob' of this constraint is fixed: it constrains nothing
# schema: accept
# a pin on a particle that is already fixed
duration: 1.0
particles:
  - {name: bob, position: [1, 0, 0], fixed: true}
constraints:
  - {type: pin, particle: bob}
