# expect: 4:28 solver.contact_iterations: 'contact_iterations' sets the sweeps of the impulse contact solver
# schema: accept
# xpbd projects body contacts within solver.iterations: the key would have no effect
solver: {integrator: xpbd, contact_iterations: 40}
duration: 1.0
planes:
  - {point: [0, 0, 0], normal: [0, 0, 1]}
rigid_bodies:
  - {shape: box, size: [0.2, 0.2, 0.2], mass: 1, position: [0, 0, 0.5]}
