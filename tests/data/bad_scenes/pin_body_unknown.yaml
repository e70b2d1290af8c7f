# expect: 7:34 constraints[0].particle.body: unknown rigid body 'crat'
# schema: accept
# a pin of a body point naming a body that does not exist (a typo)
duration: 1.0
rigid_bodies: [{name: crate, shape: box, size: [1, 1, 1], mass: 1, position: [0, 0, 0]}]
constraints:
  - {type: pin, particle: {body: crat, anchor: [0.5, 0.5, 0.5]}}
