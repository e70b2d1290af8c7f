# expect: 8:17 output.frames.dir: must not be empty
# schema: reject
# an empty frames directory
duration: 1.0
particles:
  - {position: [0, 0, 0]}
output:
  frames: {dir: ''}
