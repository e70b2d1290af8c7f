# expect: 9:5 constraints[0]: particle 'bob' starts 0.707107 m off the plane
# schema: accept
# a particle that does not start on its plane
duration: 1.0
gravity: [0, 0, -9.81]
particles:
  - {name: bob, position: [1, 0, 0]}
constraints:
  - {type: plane, particle: bob, point: [0, 0, 0], normal: [1, 0, 1]}
