# yaml-language-server: $schema=../schemas/scene.schema.json
# A flag in a turbulent wind: a 1.5 x 1 m sheet of 16 x 12 particles, pinned at
# two corners to a vertical pole, in a 6 m/s breeze along x with gusts of 2 m/s
# RMS at a 0.5 m wavelength. The drag (0.008 N s/m per particle, 1.5 N s/m for
# the whole flag: 9 N at rest in the wind, against its 3.9 N weight) holds it
# streaming out along the wind from where it is released, spread flat, instead
# of swinging down against the pole (as in flag.yaml): it droops by about 3 cm
# and flutters in the frozen gust pattern. Same bits on any thread count (the
# gusts are a function of the seed).
name: flag_in_wind
duration: 2.0
solver: {integrator: xpbd, dt: 2.0833333333333333e-3, substeps: 4, iterations: 4}
output: {rate: 30}
gravity: [0, 0, -9.81]
cloth:
  - name: flag
    corner: [0, 0, 2]
    size: [1.5, 1.0]
    resolution: [16, 12]
    axes: [[1, 0, 0], [0, 0, -1]]
    mass: 0.4
    stiffness: {stretch: 5.0e3, shear: 500.0, bend: 5.0}
    damping: 0.02
    pin: [left_corners]
fields:
  - {type: wind, velocity: [6, 0, 0], drag: 0.008, turbulence: {amplitude: 2.0, scale: 0.5, seed: 42}}
