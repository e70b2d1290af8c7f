# expect: 12:27 soft_body[0].stiffness.matching: the shape-matching stiffness 1.5 is above 1 (it would overshoot the goal)
# schema: reject
# alpha is a fraction of the way to the goal
duration: 1.0
solver: {integrator: xpbd, dt: 1.0e-3}
soft_body:
  - name: jelly
    corner: [0, 0, 0]
    size: [0.3, 0.3, 0.3]
    resolution: [4, 4, 4]
    model: shape_matching
    stiffness: {matching: 1.5}
