# expect: 7:38 fields[0].region.max: the region's max [1, -1, 1] is below its min [-1, 1, -1] in some coordinate
# schema: accept
# a region whose corners are swapped in y
duration: 1.0
fields:
  - {type: attractor, point: [0, 0, 0], strength: 1.0,
     region: {min: [-1, 1, -1], max: [1, -1, 1]}}
