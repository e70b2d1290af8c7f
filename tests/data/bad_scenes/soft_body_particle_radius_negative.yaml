# expect: 7:22 soft_body[0].particle_radius: must be >= 0 (got -0.01)
# schema: reject
# a collision radius cannot be negative
duration: 1.0
soft_body:
  - name: jelly
    particle_radius: -0.01
    corner: [0, 0, 1]
    size: [0.4, 0.4, 0.4]
    resolution: [3, 3, 3]
    stiffness: {structural: 1.0e3}
