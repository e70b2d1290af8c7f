# expect: 7:3 solver.substeps: 'substeps' applies only to the position-based integrators, not 'rk4'
# schema: accept
# substeps and iterations belong to pbd and xpbd
duration: 1.0
solver:
  integrator: rk4
  substeps: 4
