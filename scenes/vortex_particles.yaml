# yaml-language-server: $schema=../schemas/scene.schema.json
# Particles around a vortex: 24 beads start at rest on three rings about the z
# axis. The vortex (falloff 1: a swirl of s / r = 0.5 / r m/s^2) spins them up
# counter-clockwise against the drag (0.1 N s/m on 0.1 kg: time constant 1 s,
# terminal speed 0.5 / r m/s), and an attractor (falloff 0: a constant pull of
# 0.25 m/s^2 towards the origin) holds them in. They settle where the pull
# balances v^2 / r = 0.25 / r^3: on a ring of radius 1 m in the plane z = 0,
# the inner ring spiralling out to it and the outer one in, circling at 0.5 m/s
# (within 4 % of both by t = 6 s).
name: vortex_particles
duration: 6.0
output: {rate: 30}
drag: 0.1
particles:
  - {name: p0, position: [0.6000, 0.0000, 0.0], mass: 0.1, radius: 0.03}
  - {name: p1, position: [0.4243, 0.4243, 0.0], mass: 0.1, radius: 0.03}
  - {name: p2, position: [0.0000, 0.6000, 0.0], mass: 0.1, radius: 0.03}
  - {name: p3, position: [-0.4243, 0.4243, 0.0], mass: 0.1, radius: 0.03}
  - {name: p4, position: [-0.6000, 0.0000, 0.0], mass: 0.1, radius: 0.03}
  - {name: p5, position: [-0.4243, -0.4243, 0.0], mass: 0.1, radius: 0.03}
  - {name: p6, position: [-0.0000, -0.6000, 0.0], mass: 0.1, radius: 0.03}
  - {name: p7, position: [0.4243, -0.4243, 0.0], mass: 0.1, radius: 0.03}
  - {name: p8, position: [0.9239, 0.3827, 0.3], mass: 0.1, radius: 0.03}
  - {name: p9, position: [0.3827, 0.9239, 0.3], mass: 0.1, radius: 0.03}
  - {name: p10, position: [-0.3827, 0.9239, 0.3], mass: 0.1, radius: 0.03}
  - {name: p11, position: [-0.9239, 0.3827, 0.3], mass: 0.1, radius: 0.03}
  - {name: p12, position: [-0.9239, -0.3827, 0.3], mass: 0.1, radius: 0.03}
  - {name: p13, position: [-0.3827, -0.9239, 0.3], mass: 0.1, radius: 0.03}
  - {name: p14, position: [0.3827, -0.9239, 0.3], mass: 0.1, radius: 0.03}
  - {name: p15, position: [0.9239, -0.3827, 0.3], mass: 0.1, radius: 0.03}
  - {name: p16, position: [0.9899, 0.9899, -0.3], mass: 0.1, radius: 0.03}
  - {name: p17, position: [0.0000, 1.4000, -0.3], mass: 0.1, radius: 0.03}
  - {name: p18, position: [-0.9899, 0.9899, -0.3], mass: 0.1, radius: 0.03}
  - {name: p19, position: [-1.4000, 0.0000, -0.3], mass: 0.1, radius: 0.03}
  - {name: p20, position: [-0.9899, -0.9899, -0.3], mass: 0.1, radius: 0.03}
  - {name: p21, position: [-0.0000, -1.4000, -0.3], mass: 0.1, radius: 0.03}
  - {name: p22, position: [0.9899, -0.9899, -0.3], mass: 0.1, radius: 0.03}
  - {name: p23, position: [1.4000, -0.0000, -0.3], mass: 0.1, radius: 0.03}
fields:
  - {type: vortex, center: [0, 0, 0], axis: [0, 0, 1], strength: 0.5, falloff: 1.0, softening: 0.01}
  - {type: attractor, point: [0, 0, 0], strength: 0.25, falloff: 0.0, softening: 0.01}
