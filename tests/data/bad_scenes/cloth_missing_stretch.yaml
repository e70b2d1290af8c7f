# expect: 10:16 cloth[0].stiffness: missing required key 'stretch'
# schema: reject
# the structural springs need a stiffness
duration: 1.0
cloth:
  - name: sheet
    corner: [0, 0, 1]
    size: [1, 1]
    resolution: [8, 8]
    stiffness: {shear: 1.0e3}
