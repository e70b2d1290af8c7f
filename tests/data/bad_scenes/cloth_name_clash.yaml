# expect: 8:11 cloth[0].name: the generated particle name 'sheet[0,0]' is already used by particles[0]
# schema: accept
# generated names must not clash with the scene's particles
duration: 1.0
particles:
  - {name: "sheet[0,0]", position: [5, 5, 5]}
cloth:
  - name: sheet
    corner: [0, 0, 1]
    size: [1, 1]
    resolution: [2, 2]
    stiffness: {stretch: 1.0e3}
