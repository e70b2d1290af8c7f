# expect: 9:38 output.frames.camera.target: up [0, 0, 1] (the default) is parallel to the line of sight target - eye = [0, 0, -5]
# schema: accept
# a camera looking straight down with the default up
duration: 1.0
particles:
  - {position: [0, 0, 0]}
output:
  frames:
    camera: {eye: [0, 0, 5], target: [0, 0, 0]}
