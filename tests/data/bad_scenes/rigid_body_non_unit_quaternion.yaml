# expect: 6:75 rigid_bodies[0].orientation: not a unit quaternion: |q| = 2
# schema: accept
# [1, 1, 1, 1] is not normalised: physim refuses rather than guessing
duration: 1.0
rigid_bodies:
  - {shape: sphere, size: 0.1, mass: 1, position: [0, 0, 1], orientation: [1, 1, 1, 1]}
