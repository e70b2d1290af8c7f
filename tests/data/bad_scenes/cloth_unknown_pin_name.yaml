# expect: 7:11 cloth[0].pin[0]: unknown pin 'top'
# schema: reject
# pins by name are corners, edges and corner pairs
duration: 1.0
cloth:
  - name: sheet
    pin: [top]
    corner: [0, 0, 1]
    size: [1, 1]
    resolution: [8, 8]
    stiffness: {stretch: 1.0e3}
