# yaml-language-server: $schema=../schemas/scene.schema.json
# Cloth draping with and without bending: two 16 x 16 sheets, 0.8 m square,
# fall from 0.4 m onto two fixed balls of radius 0.2 m (particle spheres) and
# drape over them (xpbd, contacts with friction 0.4). The left sheet has only
# stretch and shear springs: it folds sharply and its edges reach the floor
# by 1.2 s. The right one has isometric bending hinges of plate stiffness
# D = 2e-3 N m (a stiff paper: bending length (D / (rho_A g))^(1/3) = 0.11 m
# at 0.16 kg/m^2) and drapes in broad folds whose lowest point stays 5 cm
# above the floor.
name: cloth_drape_bending
duration: 1.2
solver: {integrator: xpbd, dt: 2.0e-3, substeps: 1, iterations: 10}
output: {rate: 50}
gravity: [0, 0, -9.81]
collisions: {friction: 0.4, restitution: 0}
planes:
  - {point: [0, 0, -0.25], normal: [0, 0, 1], restitution: 0, friction: 0.6}
particles:
  - {name: left_ball, position: [-0.5, 0, 0], radius: 0.2, fixed: true}
  - {name: right_ball, position: [0.5, 0, 0], radius: 0.2, fixed: true}
cloth:
  - name: plain
    corner: [-0.9, -0.4, 0.4]
    size: [0.8, 0.8]
    resolution: [16, 16]
    mass: 0.1
    stiffness: {stretch: 1.0e4, shear: 1.0e3}
    damping: 0.2
  - name: stiff
    corner: [0.1, -0.4, 0.4]
    size: [0.8, 0.8]
    resolution: [16, 16]
    mass: 0.1
    stiffness: {stretch: 1.0e4, shear: 1.0e3}
    bending: {model: isometric, stiffness: 2.0e-3}
    damping: 0.2
