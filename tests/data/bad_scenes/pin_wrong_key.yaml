# expect: 9:32 constraints[0]: unknown key 'radius'
# schema: reject
# a key of another constraint type
duration: 1.0
gravity: [0, 0, -9.81]
particles:
  - {name: bob, position: [1, 0, 0]}
constraints:
  - {type: pin, particle: bob, radius: 1.0}
