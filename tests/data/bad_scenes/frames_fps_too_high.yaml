# expect: 8:17 output.frames.fps: must be <= 1000 (got 5000)
# schema: reject
# more frames per simulated second than the limit
duration: 1.0
particles:
  - {position: [0, 0, 0]}
output:
  frames: {fps: 5000}
