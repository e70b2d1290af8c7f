# expect: 6:84 rigid_bodies[0].restitution: must be <= 1 (got 1.5)
# schema: reject
# a body restitution above 1 would create energy in every impact
duration: 1.0
rigid_bodies:
  - {name: a, shape: sphere, size: 0.1, mass: 1, position: [0, 0, 1], restitution: 1.5}
