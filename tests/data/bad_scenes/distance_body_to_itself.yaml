# expect: 7:31 constraints[0].between: distance constraint joins rigid body 'crate' to itself
# schema: accept
# a rod between two points of one body
duration: 1.0
rigid_bodies: [{name: crate, shape: box, size: [1, 1, 1], mass: 1, position: [0, 0, 0]}]
constraints:
  - {type: distance, between: [{body: crate, anchor: [0.5, 0, 0]}, {body: crate, anchor: [0, 0.5, 0]}]}
