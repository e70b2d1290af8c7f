# expect: 8:31 rigid_bodies[0].motion.keyframes[1].t: keyframe times must increase: t = 0.5 follows t = 1
# schema: accept
# keyframes out of order
duration: 1.0
rigid_bodies:
  - {name: paddle, shape: box, size: [0.1, 1, 1], mass: 1, position: [0, 0, 0],
     motion: {keyframes: [{t: 1.0, position: [0, 0, 0]},
                          {t: 0.5, position: [1, 0, 0]}]}}
