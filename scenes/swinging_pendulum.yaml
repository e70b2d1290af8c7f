# yaml-language-server: $schema=../schemas/scene.schema.json
# A double pendulum of stiff springs swinging from a fixed pivot, with PNG frames:
# `physim run scenes/swinging_pendulum.yaml` writes swinging_pendulum_frames/frame_000000.png ... frame_000060.png
# (2 s at 30 fps, interpolated between the 60 Hz samples), and
# `physim render swinging_pendulum.h5 --frames again/` writes the same files again.
name: swinging_pendulum
duration: 2.0
gravity: [0, 0, -9.81]
solver: {integrator: dopri5, rtol: 1.0e-8, atol: 1.0e-10}
output:
  rate: 60
  frames:
    fps: 30
    size: [320, 240]
    samples: 2
    camera: {eye: [0, -4.5, 1.0], target: [0, 0, 0.8], fov: 40}
particles:
  - {name: pivot, position: [0, 0, 1.5], radius: 0.04, fixed: true}
  - {name: upper, position: [0.7, 0, 1.5], mass: 1.0, radius: 0.08}
  - {name: lower, position: [1.4, 0, 1.5], mass: 0.5, radius: 0.06}
springs:
  - {between: [pivot, upper], stiffness: 5.0e3, damping: 0.5}
  - {between: [upper, lower], stiffness: 5.0e3, damping: 0.5}
