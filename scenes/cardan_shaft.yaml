# yaml-language-server: $schema=../schemas/scene.schema.json
# A Cardan (universal) joint between two shafts that meet at beta = 0.5 rad:
# the input turns on a hinge about x, the output on a hinge about
# s2 = (cos b, 0, sin b), both through the origin, where a cross joins them
# (`type: universal`, a1 = y in the input, a2 = y x s2 in the output). No
# gravity, no friction: the input starts at 3 rad/s and the output at
# 3 cos b; from then on the output angle follows tan phi2 = tan phi1 cos b and
# its speed swings between 3 cos b and 3 / cos b twice a turn, while the two
# shafts trade kinetic energy (tests/constraints/joint_test.cpp checks both).
name: cardan_shaft
duration: 4.0
solver: {integrator: dopri5, rtol: 1.0e-8, atol: 1.0e-10}
output: {rate: 60}
rigid_bodies:
  - {name: input, shape: box, size: [0.6, 0.1, 0.05], mass: 1.0, position: [-0.4, 0, 0],
     angular_velocity: [3, 0, 0]}
  - {name: output, shape: box, size: [0.1, 0.3, 0.2], mass: 0.5,
     position: [0.3510330247561491, 0, 0.1917702154416812],
     orientation: [0.9689124217106447, 0, -0.24740395925452294, 0],
     angular_velocity: [2.31045345880221, 0, 1.2622064772118449]}
joints:
  - {name: input_bearing, type: hinge, bodies: [input, world], anchor: [-0.4, 0, 0], axis: [1, 0, 0]}
  - {name: output_bearing, type: hinge, bodies: [output, world], anchor: [0.3510330247561491, 0, 0.1917702154416812],
     axis: [0.8775825618903728, 0, 0.479425538604203]}
  - {name: cross, type: universal, bodies: [input, output], anchor: [0, 0, 0],
     axes: [[0, 1, 0], [0.479425538604203, 0, -0.8775825618903728]]}
