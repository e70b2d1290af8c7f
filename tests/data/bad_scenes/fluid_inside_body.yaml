# expect: 8:26 fluids[0].block: particle 'water[6]' starts inside rigid body 'rock'
# schema: accept
# policy: a fluid particle starting inside a rigid body is refused (the block is not carved)
duration: 1.0
solver: {integrator: pbd, dt: 0.01}
rigid_bodies: [{name: rock, shape: sphere, size: 0.05, density: 2500, position: [0.05, 0.05, 0.05]}]
fluids:
  - {name: water, block: {corner: [0, 0, 0], size: [0.1, 0.1, 0.1]}, spacing: 0.02}
