# expect: 8:17 output.frames.fps: must be > 0 (got 0)
# schema: reject
# a frame rate of zero
duration: 1.0
particles:
  - {position: [0, 0, 0]}
output:
  frames: {fps: 0}
