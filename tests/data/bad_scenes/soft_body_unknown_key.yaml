# expect: 9:5 soft_body[0]: unknown key 'bend'
# schema: reject
# a soft body has structural and shear springs only
duration: 1.0
soft_body:
  - name: jelly
    corner: [0, 0, 1]
    size: [0.5, 0.5, 0.5]
    bend: 10.0
    resolution: [4, 4, 4]
    stiffness: {structural: 1.0e3}
