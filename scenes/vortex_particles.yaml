# yaml-language-server: $schema=../schemas/scene.schema.json
# Particles around a vortex: 24 beads start at rest on three rings about the z
# axis. The vortex (falloff 1: a swirl of s / r) spins them up counter-clockwise,
# an attractor (falloff 0: a constant pull of 0.8 m/s^2 towards the axis' foot)
# holds them in, and the drag lets each settle on the orbit where the pull
# balances v^2 / r: they spiral in and circle the axis, the inner ones faster.
name: vortex_particles
duration: 8.0
output: {rate: 30, frames: {fps: 30, size: [480, 360], camera: {eye: [0, -4, 3], target: [0, 0, 0]}}}
drag: 0.02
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
  - {type: vortex, center: [0, 0, 0], axis: [0, 0, 1], strength: 0.3, falloff: 1.0, softening: 0.1}
  - {type: attractor, point: [0, 0, 0], strength: 0.8, falloff: 0.0, softening: 0.05}
