# expect: 9:18 output.frames.camera.up: must not be zero
# schema: accept
# a zero up vector
duration: 1.0
particles:
  - {position: [0, 0, 0]}
output:
  frames:
    camera: {up: [0, 0, 0]}
