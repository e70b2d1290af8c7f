# expect: 6:36 solver.constraint_feedback.stiffness: must be >= 0 (got -1.0)
# schema: reject
# a negative feedback stiffness
duration: 1.0
solver:
  constraint_feedback: {stiffness: -1.0}
