# expect: 11:22 cloth[0].bending.model: unknown bending model 'dihedrale' (did you mean 'dihedral'?)
# schema: reject
# a misspelt bending model
duration: 1.0
cloth:
  - name: sheet
    corner: [0, 0, 1]
    size: [1, 1]
    resolution: [8, 8]
    stiffness: {stretch: 1.0e4}
    bending: {model: dihedrale, stiffness: 1.0e-3}
