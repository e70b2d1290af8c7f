# expect: 7:10 planes[0]: missing required key 'normal'
# schema: reject
# a plane needs its normal
duration: 1.0
particles:
  - {position: [0, 0, 1]}
planes: [{point: [0, 0, 0]}]
