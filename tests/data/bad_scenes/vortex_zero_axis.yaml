# expect: 6:45 fields[0].axis: the axis is the zero vector
# schema: accept
# a vortex needs a direction
duration: 1.0
fields:
  - {type: vortex, center: [0, 0, 0], axis: [0, 0, 0], strength: 1.0}
