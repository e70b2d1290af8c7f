# expect: 6:14 collisions.response: 'response' has no effect with integrator xpbd
# schema: accept
# xpbd projects contacts as constraints: penalty springs and event overshoot do not apply
solver: {integrator: xpbd, dt: 1.0e-3}
duration: 1.0
collisions: {response: penalty, friction: 0.3}
particles:
  - {position: [0, 0, 1]}
planes: [{point: [0, 0, 0], normal: [0, 0, 1]}]
