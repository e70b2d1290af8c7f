# expect: 7:70 rigid_bodies[0].motion.keyframes[0].orientation: not a unit quaternion: |q| = 1.41421, must be 1 within 1e-6
# schema: accept
# a keyframe orientation that is not a rotation
duration: 1.0
rigid_bodies:
  - {name: paddle, shape: box, size: [0.1, 1, 1], mass: 1, position: [0, 0, 0],
     motion: {keyframes: [{t: 0.0, position: [0, 0, 0], orientation: [1, 1, 0, 0]}]}}
