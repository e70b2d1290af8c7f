# expect: 4:22 solver.integrator: implicit_euler does not support collisions
# schema: accept
# contact forces are not in implicit_euler's linearisation
solver: {integrator: implicit_euler}
duration: 1.0
particles:
  - {position: [0, 0, 1]}
planes: [{point: [0, 0, 0], normal: [0, 0, 1]}]
