# expect: 9:22 soft_body[0].particle_radius: 0.1 m is at least half the lattice spacing (0.2 m): neighbouring particles would overlap
# schema: accept
# the lattice spacing is the smallest of size/(resolution - 1): 0.4/2 = 0.2 m along z here, not 0.5 m along x
duration: 1.0
soft_body:
  - name: jelly
    corner: [0, 0, 1]
    size: [1.0, 1.0, 0.4]
    particle_radius: 0.1
    resolution: [3, 3, 3]
    stiffness: {structural: 1.0e3}
