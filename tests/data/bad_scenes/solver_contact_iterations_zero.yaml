# expect: 4:30 solver.contact_iterations: must be between 1 and 10000 (got 0)
# schema: reject
duration: 1.0
solver: {contact_iterations: 0}
