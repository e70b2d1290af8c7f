# expect: 9:32 constraints[0].particle: unknown particle 'bobb' (did you mean 'bob'?)
# schema: accept
# a constraint naming a particle that does not exist
duration: 1.0
gravity: [0, 0, -9.81]
particles:
  - {name: bob, position: [1, 0, 0]}
constraints:
  - {type: distance, particle: bobb, point: [0, 0, 0]}
