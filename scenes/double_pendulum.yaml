# yaml-language-server: $schema=../schemas/scene.schema.json
# A chaotic double pendulum: a pivot particle held by a pin, and two 1 kg bobs
# on rigid rods of 1 m (distance constraints), released from rest with both
# rods horizontal. Constraint forces do no work, so the total energy stays at
# its initial value (to the integrator's tolerance) while the motion is chaotic.
name: double_pendulum
duration: 20.0
solver: {integrator: dopri5, rtol: 1.0e-9, atol: 1.0e-12}
output: {rate: 60}
gravity: [0, 0, -9.81]
particles:
  - {name: pivot, position: [0, 0, 2], mass: 1.0}
  - {name: upper, position: [1, 0, 2], mass: 1.0}
  - {name: lower, position: [2, 0, 2], mass: 1.0}
constraints:
  - {type: pin, particle: pivot}
  - {type: distance, between: [pivot, upper]}
  - {type: distance, between: [upper, lower]}
