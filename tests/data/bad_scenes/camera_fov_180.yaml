# expect: 9:19 output.frames.camera.fov: must be < 180 (got 180)
# schema: reject
# a field of view of 180 degrees
duration: 1.0
particles:
  - {position: [0, 0, 0]}
output:
  frames:
    camera: {fov: 180}
