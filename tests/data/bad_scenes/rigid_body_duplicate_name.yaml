# expect: 7:12 rigid_bodies[1].name: duplicate rigid body name 'crate'
# schema: accept
# two bodies, one name
duration: 1.0
rigid_bodies:
  - {name: crate, shape: sphere, size: 0.1, mass: 1, position: [0, 0, 1]}
  - {name: crate, shape: sphere, size: 0.1, mass: 1, position: [1, 0, 1]}
