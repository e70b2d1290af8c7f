# expect: 5:51 solver.dt_max: must be > dt_min
# schema: accept
# the largest step must exceed the smallest strictly: equal bounds leave no range to adapt in
duration: 1.0
solver: {integrator: rk4, dt_min: 1.0e-4, dt_max: 1.0e-4}
