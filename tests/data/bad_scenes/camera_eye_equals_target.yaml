# expect: 9:38 output.frames.camera.target: equals eye ([1, 2, 3])
# schema: accept
# a camera looking at its own position
duration: 1.0
particles:
  - {position: [0, 0, 0]}
output:
  frames:
    camera: {eye: [1, 2, 3], target: [1, 2, 3]}
