# expect: 8:18 output.frames.size: the supersampled framebuffer's larger side would be 16384 px (8192 px x 2 samples), more than 8192
# schema: accept
# an image whose supersampled framebuffer exceeds the largest side
duration: 1.0
particles:
  - {position: [0, 0, 0]}
output:
  frames: {size: [8192, 64]}
