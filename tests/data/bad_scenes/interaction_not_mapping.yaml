# expect: 6:5 interactions[0]: expected an interaction mapping, got a string ('gravitation')
# schema: reject
# an interaction is a mapping with a type, not the type alone
duration: 1.0
interactions:
  - gravitation
