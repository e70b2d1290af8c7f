# expect: 6:5 soft_body[0]: missing required key 'stiffness'
# schema: reject
# a spring lattice needs its springs' stiffness
duration: 1.0
soft_body:
  - name: jelly
    corner: [0, 0, 0]
    size: [0.3, 0.3, 0.3]
    resolution: [4, 4, 4]
