# expect: 8:11 output.frames: expected a mapping, got a boolean (yes)
# schema: reject
# frames as a boolean instead of a mapping
duration: 1.0
particles:
  - {position: [0, 0, 0]}
output:
  frames: yes
