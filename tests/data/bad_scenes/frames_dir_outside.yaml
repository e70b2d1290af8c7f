# expect: 6:17 output.frames.dir: must be a relative path without '..' segments (got '../frames')
# schema: reject
# a scene may not write its frames outside the working directory
duration: 1.0
output:
  frames: {dir: ../frames}
particles:
  - {position: [0, 0, 0]}
