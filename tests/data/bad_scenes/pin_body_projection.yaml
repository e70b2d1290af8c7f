# expect: 8:5 constraints[0]: solver.constraint_projection does not handle constraints on rigid-body points
# schema: accept
# the post-step projection moves particles only
duration: 1.0
solver: {constraint_projection: true}
rigid_bodies: [{name: crate, shape: box, size: [1, 1, 1], mass: 1, position: [0, 0, 0]}]
constraints:
  - {type: pin, particle: {body: crate, anchor: [0.5, 0.5, 0.5]}}
