# yaml-language-server: $schema=../schemas/scene.schema.json
# Balls swept by a keyframed paddle: a kinematic box (infinite mass, deaf to
# forces) waits 0.3 s, then sweeps along x on a cubic spline through its keys
# (easing in, 2 m/s at its fastest) and stops. Five balls resting in a row on
# the floor are struck one after another and roll off ahead of it; the paddle's
# pose in the output is its keyframes' at every sample.
name: paddle_sweep
duration: 3.0
solver: {integrator: rk4, dt: 1.0e-3}
output: {rate: 30}
gravity: [0, 0, -9.81]
planes:
  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.2, friction: 0.4}
rigid_bodies:
  - name: paddle
    shape: box
    size: [0.1, 1.6, 0.3]
    mass: 5.0
    position: [-1.0, 0, 0.17]
    restitution: 0.5
    friction: 0.3
    motion:
      interpolation: cubic
      keyframes:
        - {t: 0.0, position: [-1.0, 0, 0.17]}
        - {t: 0.3, position: [-1.0, 0, 0.17]}
        - {t: 0.8, position: [-0.6, 0, 0.17]}
        - {t: 1.3, position: [0.4, 0, 0.17]}
        - {t: 1.8, position: [1.2, 0, 0.17]}
        - {t: 2.2, position: [1.4, 0, 0.17]}
  - {name: ball0, shape: sphere, size: 0.1, mass: 0.5, position: [-0.6, -0.6, 0.1], restitution: 0.5}
  - {name: ball1, shape: sphere, size: 0.1, mass: 0.5, position: [-0.4, -0.3, 0.1], restitution: 0.5}
  - {name: ball2, shape: sphere, size: 0.1, mass: 0.5, position: [-0.2, 0.0, 0.1], restitution: 0.5}
  - {name: ball3, shape: sphere, size: 0.1, mass: 0.5, position: [0.0, 0.3, 0.1], restitution: 0.5}
  - {name: ball4, shape: sphere, size: 0.1, mass: 0.5, position: [0.2, 0.6, 0.1], restitution: 0.5}
