# yaml-language-server: $schema=../schemas/scene.schema.json
# A chain of 10 hinged links (`joints`, type hinge): boxes 0.04 x 0.04 x 0.2 m
# of 0.1 kg, laid out horizontally from the world hinge at (0, 0, 2) and
# released. Every hinge turns about the world y axis, so the chain stays in
# the x-z plane (each hinge is 5 rows of the constraint solve: the anchors
# coincide, the axes stay parallel). Jointed links do not collide with each
# other; the others would, and the contact solver's impulses are not coupled
# to the joint rows, so the links are staggered 5 cm apart along the hinge
# axis (as the plates of a bicycle chain) and pass each other as the chain
# whips. Over the 2 s the joints hold to |C| < 4e-10 and the energy drifts
# by 3e-8 J of 19.6 J (dopri5, rtol 1e-8).
name: hinged_chain
duration: 2.0
solver: {integrator: dopri5, rtol: 1.0e-8, atol: 1.0e-10}
output: {rate: 60}
gravity: [0, 0, -9.81]
rigid_bodies:
  - {name: link0, shape: box, size: [0.04, 0.04, 0.2], mass: 0.1, position: [0.10, 0.00, 2], orientation: [0.7071067811865476, 0, 0.7071067811865476, 0]}
  - {name: link1, shape: box, size: [0.04, 0.04, 0.2], mass: 0.1, position: [0.30, 0.05, 2], orientation: [0.7071067811865476, 0, 0.7071067811865476, 0]}
  - {name: link2, shape: box, size: [0.04, 0.04, 0.2], mass: 0.1, position: [0.50, 0.10, 2], orientation: [0.7071067811865476, 0, 0.7071067811865476, 0]}
  - {name: link3, shape: box, size: [0.04, 0.04, 0.2], mass: 0.1, position: [0.70, 0.15, 2], orientation: [0.7071067811865476, 0, 0.7071067811865476, 0]}
  - {name: link4, shape: box, size: [0.04, 0.04, 0.2], mass: 0.1, position: [0.90, 0.20, 2], orientation: [0.7071067811865476, 0, 0.7071067811865476, 0]}
  - {name: link5, shape: box, size: [0.04, 0.04, 0.2], mass: 0.1, position: [1.10, 0.25, 2], orientation: [0.7071067811865476, 0, 0.7071067811865476, 0]}
  - {name: link6, shape: box, size: [0.04, 0.04, 0.2], mass: 0.1, position: [1.30, 0.30, 2], orientation: [0.7071067811865476, 0, 0.7071067811865476, 0]}
  - {name: link7, shape: box, size: [0.04, 0.04, 0.2], mass: 0.1, position: [1.50, 0.35, 2], orientation: [0.7071067811865476, 0, 0.7071067811865476, 0]}
  - {name: link8, shape: box, size: [0.04, 0.04, 0.2], mass: 0.1, position: [1.70, 0.40, 2], orientation: [0.7071067811865476, 0, 0.7071067811865476, 0]}
  - {name: link9, shape: box, size: [0.04, 0.04, 0.2], mass: 0.1, position: [1.90, 0.45, 2], orientation: [0.7071067811865476, 0, 0.7071067811865476, 0]}
joints:
  - {name: hinge0, type: hinge, bodies: [link0, world], anchor: [0.0, 0.00, 2], axis: [0, 1, 0]}
  - {name: hinge1, type: hinge, bodies: [link1, link0], anchor: [0.2, 0.05, 2], axis: [0, 1, 0]}
  - {name: hinge2, type: hinge, bodies: [link2, link1], anchor: [0.4, 0.10, 2], axis: [0, 1, 0]}
  - {name: hinge3, type: hinge, bodies: [link3, link2], anchor: [0.6, 0.15, 2], axis: [0, 1, 0]}
  - {name: hinge4, type: hinge, bodies: [link4, link3], anchor: [0.8, 0.20, 2], axis: [0, 1, 0]}
  - {name: hinge5, type: hinge, bodies: [link5, link4], anchor: [1.0, 0.25, 2], axis: [0, 1, 0]}
  - {name: hinge6, type: hinge, bodies: [link6, link5], anchor: [1.2, 0.30, 2], axis: [0, 1, 0]}
  - {name: hinge7, type: hinge, bodies: [link7, link6], anchor: [1.4, 0.35, 2], axis: [0, 1, 0]}
  - {name: hinge8, type: hinge, bodies: [link8, link7], anchor: [1.6, 0.40, 2], axis: [0, 1, 0]}
  - {name: hinge9, type: hinge, bodies: [link9, link8], anchor: [1.8, 0.45, 2], axis: [0, 1, 0]}
