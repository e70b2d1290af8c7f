# expect: 6:5 particles[0]: particle 'ball' starts inside planes[0]
# schema: accept
# a sphere that starts half through the floor (only the loader knows positions)
duration: 1.0
particles:
  - {name: ball, position: [0, 0, 0.05], radius: 0.1}
planes:
  - {point: [0, 0, 0], normal: [0, 0, 1]}
