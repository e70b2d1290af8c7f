# expect: 8:12 output.frames: unknown key 'fsp' (did you mean 'fps'?)
# schema: reject
# a misspelt frames key
duration: 1.0
particles:
  - {position: [0, 0, 0]}
output:
  frames: {fsp: 30}
