# expect: 7:90 constraints[0].between[1].anchor: must have 3 components (got 2)
# schema: reject
# a rod to a body point whose anchor has two coordinates
duration: 1.0
rigid_bodies: [{name: crate, shape: box, size: [1, 1, 1], mass: 1, position: [0, 0, 0]}]
constraints:
  - {type: distance, between: [{body: crate, anchor: [0.5, 0, 0]}, {body: crate, anchor: [0, 0]}]}
