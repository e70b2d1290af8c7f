# yaml-language-server: $schema=../schemas/scene.schema.json
# A flag in a turbulent wind: the sheet of flag.yaml, pinned at two corners to a
# vertical pole, in a 6 m/s breeze along x with gusts of 2 m/s RMS at a 0.5 m
# wavelength. The drag (0.004 N s/m per particle, 1.5 N s/m for the whole flag)
# lifts it from hanging towards streaming out along the wind, where it flutters
# in the frozen gust pattern. Same bits on any thread count (the gusts are a
# function of the seed).
name: flag_in_wind
duration: 3.0
solver: {integrator: xpbd, dt: 2.0833333333333333e-3, substeps: 4, iterations: 4}
output: {rate: 30}
gravity: [0, 0, -9.81]
cloth:
  - name: flag
    corner: [0, 0, 2]
    size: [1.5, 1.0]
    resolution: [24, 16]
    axes: [[1, 0, 0], [0, 0, -1]]
    mass: 0.4
    stiffness: {stretch: 5.0e3, shear: 500.0, bend: 5.0}
    damping: 0.02
    pin: [left_corners]
fields:
  - {type: wind, velocity: [6, 0, 0], drag: 0.004, turbulence: {amplitude: 2.0, scale: 0.5, seed: 42}}
