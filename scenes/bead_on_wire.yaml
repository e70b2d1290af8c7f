# yaml-language-server: $schema=../schemas/scene.schema.json
# The course's bead on a wire: a 1 kg bead on a vertical circular wire of radius
# 1 m about (0, 0, 1), released from rest level with the centre. The wire's
# force is lambda r with the course's lambda = (-f.r - m v.v) / (r.r); physim
# solves it at every derivative evaluation (constraints[0] has two rows: the
# wire's plane y = 0 and the sphere |x - c| = 1).
name: bead_on_wire
duration: 10.0
solver: {integrator: dopri5, rtol: 1.0e-8, atol: 1.0e-10}
output: {rate: 60}
gravity: [0, 0, -9.81]
particles:
  - {name: bead, position: [1, 0, 1], mass: 1.0}
constraints:
  - {type: circle, particle: bead, center: [0, 0, 1], axis: [0, 1, 0], radius: 1.0}
