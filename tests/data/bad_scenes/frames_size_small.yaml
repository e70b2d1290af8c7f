# expect: 8:19 output.frames.size[0]: must be from 16 to 8192 (got 8)
# schema: reject
# an image narrower than the smallest size
duration: 1.0
particles:
  - {position: [0, 0, 0]}
output:
  frames: {size: [8, 480]}
