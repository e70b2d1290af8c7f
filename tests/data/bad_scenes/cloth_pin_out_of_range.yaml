# expect: 7:15 cloth[0].pin[0][1]: grid index 8 out of range along the second axis (j)
# schema: accept
# indices run from 0 to resolution - 1: only the loader knows the resolution
duration: 1.0
cloth:
  - name: sheet
    pin: [[0, 8]]
    corner: [0, 0, 1]
    size: [1, 1]
    resolution: [8, 8]
    stiffness: {stretch: 1.0e3}
