# expect: 6:5 fields[0]: missing required key 'point'
# schema: reject
# an attractor must say where
duration: 1.0
fields:
  - {type: attractor, strength: 1.0}
