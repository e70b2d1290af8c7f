# expect: 6:12 fields[0].type: unknown field type 'vortx' (did you mean 'vortex'?)
# schema: reject
# a misspelt field type
duration: 1.0
fields:
  - {type: vortx, center: [0, 0, 0], strength: 1.0}
