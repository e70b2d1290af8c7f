# expect: 8:15 springs[0].between: spring connects rigid body 'crate' to itself
# schema: accept
# two points of one body: an internal force does nothing
duration: 1.0
rigid_bodies:
  - {name: crate, shape: box, size: [1, 1, 1], mass: 1, position: [0, 0, 1]}
springs:
  - {between: [{body: crate}, {body: crate, anchor: [0, 0, 0.5]}], stiffness: 10}
