# yaml-language-server: $schema=../schemas/scene.schema.json
# A box, a tilted spinning box, a capsule, a cylinder and a ball dropped on a
# floor with restitution 0.5 and friction 0.5: they bounce, tip over onto a
# face and slide to a stop; the can lands on its side and rolls on, and the
# ball, thrown with backspin, skids
# until it rolls at a constant speed (bodies against planes by
# sequential impulses; bodies do not collide with each other yet, so they
# start apart).
name: crates_on_floor
duration: 3.0
gravity: [0, 0, -9.81]
solver: {integrator: rk4, dt: 1.0e-3}
output: {rate: 100}
planes:
  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.5, friction: 0.5}
rigid_bodies:
  - {name: crate, shape: box, size: [0.4, 0.3, 0.2], density: 500.0, position: [0, 0, 0.6]}
  - {name: tumbler, shape: box, size: [0.4, 0.3, 0.2], density: 500.0, position: [1, 0, 0.8],
     orientation: [0.9659258262890683, 0.1830127018922193, 0.1830127018922193, 0.0],
     angular_velocity: [0, 0, 2.0]}
  - {name: pill, shape: capsule, size: [0.05, 0.3], density: 1000.0, position: [2, 0, 0.6],
     orientation: [0.9238795325112867, 0.3826834323650898, 0, 0]}
  - {name: can, shape: cylinder, size: [0.1, 0.3], density: 800.0, position: [3, 0, 0.6],
     orientation: [0.9238795325112867, 0.3826834323650898, 0, 0], velocity: [0.5, 0, 0]}
  - {name: ball, shape: sphere, size: 0.1, density: 1000.0, position: [4, 0, 1.0], velocity: [1.0, 0, 0],
     angular_velocity: [0, -5.0, 0]}
