# expect: 10:29 springs[0].between[1].body: unknown rigid body 'crat' (did you mean 'crate'?)
# schema: accept
# a misspelt body in a spring end
duration: 1.0
particles:
  - {name: hook, position: [0, 0, 2], fixed: true}
rigid_bodies:
  - {name: crate, shape: box, size: [1, 1, 1], mass: 1, position: [0, 0, 1]}
springs:
  - {between: [hook, {body: crat}], stiffness: 10}
