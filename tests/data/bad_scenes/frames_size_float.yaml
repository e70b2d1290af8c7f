# expect: 8:19 output.frames.size[0]: expected an integer number of pixels, got a number (640.5)
# schema: reject
# a fractional number of pixels
duration: 1.0
particles:
  - {position: [0, 0, 0]}
output:
  frames: {size: [640.5, 480]}
