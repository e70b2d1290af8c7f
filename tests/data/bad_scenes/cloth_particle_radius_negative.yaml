# expect: 7:22 cloth[0].particle_radius: must be >= 0 (got -0.01)
# schema: reject
# a collision radius cannot be negative
duration: 1.0
cloth:
  - name: sheet
    particle_radius: -0.01
    corner: [0, 0, 1]
    size: [1, 1]
    resolution: [4, 4]
    stiffness: {stretch: 1.0e3}
