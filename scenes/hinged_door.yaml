# yaml-language-server: $schema=../schemas/scene.schema.json
# A door on a hinge (`joints`, type hinge) whose axis leans 0.1 rad off the
# vertical, so gravity swings the door back towards its lowest position: a
# 20 kg slab 0.8 x 0.04 x 2.0 m hinged along its edge x = 0, pushed open at
# 2 rad/s about the hinge axis, slowed by its angular_damping. The initial
# angular velocity is along the axis (a hinge refuses any other), and the
# hinge axis through (0, 0, 1) is given in world coordinates at t = 0; the
# centre of mass moves with omega x (x - anchor), so the hinge point starts at rest.
name: hinged_door
duration: 4.0
solver: {integrator: dopri5, rtol: 1.0e-8, atol: 1.0e-10}
output: {rate: 60}
gravity: [0, 0, -9.81]
rigid_bodies:
  - name: door
    shape: box
    size: [0.8, 0.04, 2.0]
    mass: 20.0
    position: [0.4, 0, 1.0]
    angular_velocity: [0.2, 0, 1.99]   # 2 x (0.1, 0, 0.995), along the axis
    velocity: [0, 0.796, 0]            # omega x (x - anchor): the hinge point at rest
    angular_damping: 0.5
joints:
  - {name: hinge, type: hinge, bodies: [door, world], anchor: [0, 0, 1], axis: [0.1, 0, 0.995]}
