# yaml-language-server: $schema=../schemas/scene.schema.json
# A flag pinned at two corners to a vertical pole (the z axis), released flat and
# horizontal: it droops and swings down under gravity. 24 x 16 particles, stretch,
# shear and bend springs, XPBD with 4 substeps of 4 sweeps per step of 1/480 s.
name: flag
duration: 3.0
solver: {integrator: xpbd, dt: 2.0833333333333333e-3, substeps: 4, iterations: 4}
output: {rate: 30}
gravity: [0, 0, -9.81]
drag: 0.01
cloth:
  - name: flag
    corner: [0, 0, 2]
    size: [1.5, 1.0]
    resolution: [24, 16]
    axes: [[1, 0, 0], [0, 1, 0]]
    mass: 0.4
    stiffness: {stretch: 5.0e3, shear: 500.0, bend: 5.0}
    damping: 0.02
    pin: [left_corners]
