# yaml-language-server: $schema=../schemas/scene.schema.json
# A heavy symmetric top: a disc (cylinder r = 0.1 m, 4 cm thick, 1 kg) on a
# massless 0.2 m stick whose tip is held at a pivot by a stiff zero-length
# spring. Spun at 400 rad/s about its axis, tilted 30 degrees, it precesses
# about the vertical at about m g l / (I_3 omega_3) = 0.98 rad/s instead of falling
# (I_3 = m r^2/2 = 0.005 kg m^2, l = 0.2 m), nodding slightly (nutation).
name: spinning_top
duration: 6.0
gravity: [0, 0, -9.81]
solver: {integrator: dopri5, rtol: 1.0e-8, atol: 1.0e-11}
output: {rate: 60}
particles:
  - {name: pivot, position: [0, 0, 1], fixed: true}
rigid_bodies:
  - name: top
    shape: cylinder
    size: [0.1, 0.04]                 # radius, thickness along body z [m]
    mass: 1.0
    position: [0, -0.1, 1.1732050807568877]          # pivot + R (0, 0, 0.2)
    orientation: [0.9659258262890683, 0.25881904510252074, 0, 0]   # 30 deg about x
    angular_velocity: [0, -200.0, 346.41016151377545]  # 400 rad/s along the tilted axis
springs:
  - {between: [pivot, {body: top, anchor: [0, 0, -0.2]}], stiffness: 1.0e5, damping: 20.0, rest_length: 0.0}
