# expect: 4:22 solver.integrator: integrator 'symplectic_euler' does not support rigid_bodies
# schema: accept
# symplectic_euler splits y into [x | v]; pbd and xpbd advance bodies themselves
solver: {integrator: symplectic_euler}
duration: 1.0
rigid_bodies:
  - {shape: box, size: [0.2, 0.2, 0.2], mass: 1, position: [0, 0, 1]}
