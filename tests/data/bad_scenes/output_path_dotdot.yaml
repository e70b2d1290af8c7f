# expect: 5:16 output.path: must be a relative path without '..' segments (got 'runs/../../up.h5')
# schema: reject
# '..' climbs out of the working directory
duration: 1.0
output: {path: runs/../../up.h5}
particles:
  - {position: [0, 0, 0]}
