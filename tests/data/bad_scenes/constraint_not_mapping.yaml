# expect: 8:5 constraints[0]: expected a constraint mapping, got a string ('pin')
# schema: reject
# a constraint is a mapping with a type, not the type alone
duration: 1.0
particles:
  - {name: a, position: [0, 0, 1]}
constraints:
  - pin
