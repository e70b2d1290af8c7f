# expect: 6:41 rigid_bodies[0].density: both mass and density are given
# schema: reject
# mass and density are two ways of saying one thing
duration: 1.0
rigid_bodies:
  - {shape: sphere, size: 0.1, mass: 1, density: 2, position: [0, 0, 0]}
