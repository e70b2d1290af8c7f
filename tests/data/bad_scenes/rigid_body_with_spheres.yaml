# expect: 8:1 rigid_bodies: rigid bodies do not collide with particles in this version
# schema: accept
# two spheres that would pass through the crate
duration: 1.0
particles:
  - {position: [0, 0, 3], radius: 0.1}
  - {position: [1, 0, 3], radius: 0.1}
rigid_bodies:
  - {name: crate, shape: box, size: [1, 1, 1], mass: 1, position: [0, 0, 1]}
