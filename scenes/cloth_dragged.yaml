# yaml-language-server: $schema=../schemas/scene.schema.json
# A cloth corner dragged along a path: a 12 x 12 sheet hangs from a stiff spring
# between one corner and a small keyframed sphere (a "hand"), which loops round
# a horizontal circle of 0.5 m radius every 4 s on a cubic spline through eight
# keys. The sheet swings out and trails behind the hand. Keyframed bodies cannot
# carry constraints; a stiff spring is the handle.
name: cloth_dragged
duration: 4.0
solver: {integrator: dopri5, rtol: 1.0e-5}
output: {rate: 30}
gravity: [0, 0, -9.81]
drag: 0.002
cloth:
  - name: sheet
    corner: [0.5, 0, 1.5]
    size: [0.6, 0.6]
    resolution: [12, 12]
    axes: [[1, 0, 0], [0, 0, -1]]
    mass: 0.4
    stiffness: {stretch: 200.0, shear: 20.0, bend: 0.2}
    damping: 0.02
rigid_bodies:
  - name: hand
    shape: sphere
    size: 0.03
    mass: 0.1
    position: [0.5, 0, 1.5]
    motion:
      interpolation: cubic
      loop: true
      keyframes:
        - {t: 0.0, position: [0.5, 0, 1.5]}
        - {t: 0.5, position: [0.35355339059327373, 0.35355339059327373, 1.5]}
        - {t: 1.0, position: [0, 0.5, 1.5]}
        - {t: 1.5, position: [-0.35355339059327373, 0.35355339059327373, 1.5]}
        - {t: 2.0, position: [-0.5, 0, 1.5]}
        - {t: 2.5, position: [-0.35355339059327373, -0.35355339059327373, 1.5]}
        - {t: 3.0, position: [0, -0.5, 1.5]}
        - {t: 3.5, position: [0.35355339059327373, -0.35355339059327373, 1.5]}
        - {t: 4.0, position: [0.5, 0, 1.5]}
springs:
  - {between: ["sheet[0,0]", {body: hand}], stiffness: 1000.0, damping: 2.0, rest_length: 0.0}
