# expect: 7:14 rigid_bodies[0].inertia: not a rigid body's inertia tensor: its principal moments violate the triangle inequality
# schema: accept
# positive definite, but no mass distribution has I1 + I2 < I3
duration: 1.0
rigid_bodies:
  - shape: box
    inertia: [1, 1, 3]
    size: [1, 1, 1]
    mass: 1
    position: [0, 0, 1]
