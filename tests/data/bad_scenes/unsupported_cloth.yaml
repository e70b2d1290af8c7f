# expect: 5:1 cloth: 'cloth' is not supported by this version of physim
# schema: reject
# a key DESIGN.md plans but this build lacks
duration: 1.0
cloth:
  - {name: sheet, corner: [0, 0, 0], size: [1, 1], resolution: [4, 4]}
