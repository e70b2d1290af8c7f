# expect: 7:13 solver.adaptive: step doubling wraps fixed-step explicit methods, not 'xpbd'
# schema: accept
# position-based steps have no error estimate to control
duration: 1.0
solver:
  integrator: xpbd
  adaptive: doubling
