# expect: 6:9 output.path: must be a relative path without '..' segments (got '/tmp/escape.h5')
# schema: reject
# a scene may not write outside the working directory
duration: 1.0
output:
  path: /tmp/escape.h5
particles:
  - {position: [0, 0, 0]}
