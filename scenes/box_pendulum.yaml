# yaml-language-server: $schema=../schemas/scene.schema.json
# A physical pendulum: a 2 kg cube of edge s = 0.5 m hanging from one corner,
# pinned at the world point (0, 0, 1) (`pin` of a rigid-body point). At rest
# the body diagonal is vertical, the centre of mass d = s sqrt(3)/2 = 0.4330 m
# below the pivot; it starts tilted by theta0 = 0.1 rad about the world x axis.
# A cube's central inertia is isotropic, M s^2/6, so about any horizontal axis
# through the corner I_p = M s^2/6 + M d^2 = (11/12) M s^2 (parallel axis), and
# it swings as a simple pendulum of length I_p/(M d) = 0.5293 m: period
# 4 sqrt(I_p/(M g d)) K(sin(theta0/2)) = 1.46030 s, which is the small-angle
# 2 pi sqrt(I_p/(M g d)) = 1.45939 s times 1 + theta0^2/16 = 1.000625.
# The orientation maps the body diagonal (1, 1, 1)/sqrt(3) to the world's up
# axis, then tilts it by theta0 about x; the position puts the corner
# (s/2, s/2, s/2) at the pivot.
name: box_pendulum
duration: 6.0
solver: {integrator: dopri5, rtol: 1.0e-10, atol: 1.0e-12}
output: {rate: 200}
gravity: [0, 0, -9.81]
rigid_bodies:
  - name: cube
    shape: box
    size: [0.5, 0.5, 0.5]
    mass: 2.0
    position: [0.0, 0.04322913748137466, 0.5691505579989498]
    orientation: [0.870717864937546, 0.3690365388088393, -0.32465134633563675, -0.01624610799705398]
constraints:
  - {type: pin, particle: {body: cube, anchor: [0.25, 0.25, 0.25]}, point: [0, 0, 1]}
