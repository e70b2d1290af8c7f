# expect: 7:14 rigid_bodies[0].inertia: not a rigid body's inertia tensor: it is not symmetric
# schema: accept
# I_xy != I_yx
duration: 1.0
rigid_bodies:
  - shape: box
    inertia: [[1, 0.1, 0], [0, 1, 0], [0, 0, 1]]
    size: [1, 1, 1]
    mass: 1
    position: [0, 0, 1]
