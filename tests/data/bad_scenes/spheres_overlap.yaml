# expect: 7:5 particles[1]: particle 'b' starts overlapping particle 'a'
# schema: accept
# two spheres that start inside each other
duration: 1.0
particles:
  - {name: a, position: [0, 0, 0], radius: 0.1}
  - {name: b, position: [0.15, 0, 0], radius: 0.1}
