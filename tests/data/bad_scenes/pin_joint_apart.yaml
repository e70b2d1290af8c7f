# expect: 8:63 constraints[0].to: the two ends of the joint start 0.5 m apart
# schema: accept
# a ball joint whose two body points do not coincide at t = 0
duration: 1.0
rigid_bodies: [{name: a, shape: box, size: [1, 1, 1], mass: 1, position: [0, 0, 0]},
               {name: b, shape: box, size: [1, 1, 1], mass: 1, position: [1.5, 0, 0]}]
constraints:
  - {type: pin, particle: {body: a, anchor: [0.5, 0, 0]}, to: {body: b, anchor: [-0.5, 0, 0]}}
