# expect: 11:12 soft_body[0].model: model shape_matching is a position projection, which integrator rk4 does not have
# schema: accept
# shape matching needs a position-based integrator
duration: 1.0
solver: {integrator: rk4, dt: 1.0e-3}
soft_body:
  - name: jelly
    corner: [0, 0, 0]
    size: [0.3, 0.3, 0.3]
    resolution: [4, 4, 4]
    model: shape_matching
