# expect: 8:1 constraints: constraints are not supported by solver.integrator = implicit_euler (its line
# schema: accept
# constraints with the implicit integrator, which cannot take them
duration: 1.0
solver: {integrator: implicit_euler, dt: 1.0e-3}
particles:
  - {name: bob, position: [1, 0, 0]}
constraints:
  - {type: distance, particle: bob, point: [0, 0, 0]}
