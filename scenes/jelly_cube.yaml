# yaml-language-server: $schema=../schemas/scene.schema.json
# A jelly cube: a 6 x 6 x 6 lattice 0.4 m wide with structural, face- and
# body-diagonal springs, dropped from 1.3 m onto a floor (restitution 0.5,
# friction 0.5). Until it touches, the projections move equal masses by equal
# and opposite amounts, so its centre of mass follows the discrete free fall of
# the substeps h exactly, z_n = 1.5 - g h^2 n (n + 1) / 2, whatever the springs
# do. The floor is a contact constraint inside the projection (xpbd: no
# collision events): the cube lands at about 0.51 s, squashes, bounces and
# settles on it; no particle is ever below z = 0.
name: jelly_cube
duration: 2.0
solver: {integrator: xpbd, dt: 1.0416666666666667e-3, substeps: 2, iterations: 6}
output: {rate: 60}
gravity: [0, 0, -9.81]
planes:
  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.5, friction: 0.5}
soft_body:
  - name: jelly
    corner: [-0.2, -0.2, 1.3]
    size: [0.4, 0.4, 0.4]
    resolution: [6, 6, 6]
    mass: 2.0
    stiffness: {structural: 2.0e3, shear: 1.0e3}
    damping: 0.5
