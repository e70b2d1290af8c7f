# expect: 7:14 rigid_bodies[0].inertia: not a rigid body's inertia tensor: it is not positive definite
# schema: accept
# eigenvalues -1, 1, 3
duration: 1.0
rigid_bodies:
  - shape: box
    inertia: [[1, 2, 0], [2, 1, 0], [0, 0, 1]]
    size: [1, 1, 1]
    mass: 1
    position: [0, 0, 1]
