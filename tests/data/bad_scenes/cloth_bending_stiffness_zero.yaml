# expect: 11:44 cloth[0].bending.stiffness: must be > 0 (got 0)
# schema: reject
# a bending stiffness of zero: leave out `bending` for none
duration: 1.0
cloth:
  - name: sheet
    corner: [0, 0, 1]
    size: [1, 1]
    resolution: [8, 8]
    stiffness: {stretch: 1.0e4}
    bending: {model: isometric, stiffness: 0}
