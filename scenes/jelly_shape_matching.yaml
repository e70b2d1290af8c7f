# yaml-language-server: $schema=../schemas/scene.schema.json
# A jelly of shape matching (Müller et al. 2005): a 5 x 5 x 5 lattice 0.4 m
# wide without springs, one cluster pulled towards the best rigid image of its
# rest shape with alpha = 0.2 per iteration, dropped from 1 m onto a floor
# (restitution 0, friction 0.5). Before it lands the projection leaves the
# free fall untouched (its goals are the prediction itself, a translation of
# the rest shape). It lands at about 0.43 s, squashes for a few milliseconds
# (between two samples) and, pulled back to its shape by the cluster, bounces
# to 0.19 m: restitution 0 stops only the contact, the bounce is the jelly's
# own elasticity. A second, lower bounce, and it rests on the floor from 1.2 s.
name: jelly_shape_matching
duration: 2.0
solver: {integrator: xpbd, dt: 2.0e-3, substeps: 2, iterations: 4}
output: {rate: 50}
gravity: [0, 0, -9.81]
planes:
  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0, friction: 0.5}
soft_body:
  - name: jelly
    corner: [-0.2, -0.2, 1.0]
    size: [0.4, 0.4, 0.4]
    resolution: [5, 5, 5]
    mass: 2.0
    model: shape_matching
    stiffness: {matching: 0.2}
