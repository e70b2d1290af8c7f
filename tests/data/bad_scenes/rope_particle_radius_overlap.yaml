# expect: 6:97 rope[0].particle_radius: 0.2 m is at least half the segment length (0.25 m): neighbouring particles would overlap
# schema: accept
# spheres larger than half the spacing overlap their neighbours at rest
duration: 1.0
rope:
  - {name: r, start: [0, 0, 1], end: [1, 0, 1], segments: 4, stiffness: 1.0e3, particle_radius: 0.2}
