# yaml-language-server: $schema=../schemas/scene.schema.json
# A large-amplitude simple pendulum: a 1 kg bob on a massless rod of 1 m from a
# fixed point, released from rest at theta0 = 2 rad (115 degrees) from the
# downward vertical. Its period is 4 sqrt(L/g) K(sin(theta0/2)) = 2.6659 s
# (K the complete elliptic integral of the first kind), 33 % longer than the
# small-angle 2 pi sqrt(L/g) = 2.0061 s.
name: pendulum
duration: 10.0
solver: {integrator: dopri5, rtol: 1.0e-10, atol: 1.0e-12}
output: {rate: 100}
gravity: [0, 0, -9.81]
particles:
  - {name: bob, position: [0.9092974268256817, 0, 0.4161468365471424], mass: 1.0}
constraints:
  - {type: distance, particle: bob, point: [0, 0, 0]}
