# expect: 9:12 constraints[0].type: unknown constraint type 'pinn' (did you mean 'pin'?)
# schema: reject
# a misspelt constraint type
duration: 1.0
gravity: [0, 0, -9.81]
particles:
  - {name: bob, position: [1, 0, 0]}
constraints:
  - {type: pinn, particle: bob}
