# expect: 9:19 output.frames.camera.eye: given without target
# schema: reject
# an eye without a target
duration: 1.0
particles:
  - {position: [0, 0, 0]}
output:
  frames:
    camera: {eye: [0, -5, 1]}
