# expect: 8:18 output.frames.size: expected a list of 2 integers (width, height), got a list of 1
# schema: reject
# a size with one side
duration: 1.0
particles:
  - {position: [0, 0, 0]}
output:
  frames: {size: [640]}
