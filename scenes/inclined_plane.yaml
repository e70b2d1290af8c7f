# yaml-language-server: $schema=../schemas/scene.schema.json
# A particle sliding without friction on a plane inclined at 30 degrees (a
# plane constraint: the particle can neither leave nor lift off it). Released
# from rest, it accelerates down the slope at g sin 30 = 4.905 m/s^2, so after
# t seconds it has moved g sin(30) t^2 / 2 along the slope.
name: inclined_plane
duration: 2.0
solver: {integrator: rk4, dt: 1.0e-3}
output: {rate: 50}
gravity: [0, 0, -9.81]
particles:
  - {name: block, position: [0, 0, 0], mass: 2.0}
constraints:
  - {type: plane, particle: block, point: [0, 0, 0], normal: [0.5, 0, 0.8660254037844386]}
