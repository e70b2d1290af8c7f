# expect: 6:5 rigid_bodies[0]: neither mass nor density is given
# schema: reject
# a body needs a mass
duration: 1.0
rigid_bodies:
  - {shape: box, size: [1, 1, 1], position: [0, 0, 1]}
