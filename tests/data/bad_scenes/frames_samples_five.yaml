# expect: 8:21 output.frames.samples: must be from 1 to 4 (got 5)
# schema: reject
# more supersampling than the limit
duration: 1.0
particles:
  - {position: [0, 0, 0]}
output:
  frames: {samples: 5}
