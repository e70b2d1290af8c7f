# yaml-language-server: $schema=../schemas/scene.schema.json
# A rope bridge: two ropes 4 m long, 20 segments each, pinned at both ends,
# joined by a cross spring at every inner particle (springs name the generated
# particles left[k] and right[k]). 5 kg of deck per rope sags under gravity and
# settles under the dampers and a little drag. XPBD, 2 substeps of 8 sweeps.
name: rope_bridge
duration: 3.0
solver: {integrator: xpbd, dt: 1.6666666666666667e-3, substeps: 2, iterations: 8}
output: {rate: 30}
gravity: [0, 0, -9.81]
drag: 0.5
rope:
  - {name: left, start: [0, 0, 1], end: [4, 0, 1], segments: 20, mass: 5.0, stiffness: 2.0e4, bend: 20.0,
     damping: 1.0, pin: [start, end]}
  - {name: right, start: [0, 0.6, 1], end: [4, 0.6, 1], segments: 20, mass: 5.0, stiffness: 2.0e4, bend: 20.0,
     damping: 1.0, pin: [start, end]}
springs:
  - {between: ["left[1]", "right[1]"], stiffness: 2.0e3, damping: 0.5}
  - {between: ["left[2]", "right[2]"], stiffness: 2.0e3, damping: 0.5}
  - {between: ["left[3]", "right[3]"], stiffness: 2.0e3, damping: 0.5}
  - {between: ["left[4]", "right[4]"], stiffness: 2.0e3, damping: 0.5}
  - {between: ["left[5]", "right[5]"], stiffness: 2.0e3, damping: 0.5}
  - {between: ["left[6]", "right[6]"], stiffness: 2.0e3, damping: 0.5}
  - {between: ["left[7]", "right[7]"], stiffness: 2.0e3, damping: 0.5}
  - {between: ["left[8]", "right[8]"], stiffness: 2.0e3, damping: 0.5}
  - {between: ["left[9]", "right[9]"], stiffness: 2.0e3, damping: 0.5}
  - {between: ["left[10]", "right[10]"], stiffness: 2.0e3, damping: 0.5}
  - {between: ["left[11]", "right[11]"], stiffness: 2.0e3, damping: 0.5}
  - {between: ["left[12]", "right[12]"], stiffness: 2.0e3, damping: 0.5}
  - {between: ["left[13]", "right[13]"], stiffness: 2.0e3, damping: 0.5}
  - {between: ["left[14]", "right[14]"], stiffness: 2.0e3, damping: 0.5}
  - {between: ["left[15]", "right[15]"], stiffness: 2.0e3, damping: 0.5}
  - {between: ["left[16]", "right[16]"], stiffness: 2.0e3, damping: 0.5}
  - {between: ["left[17]", "right[17]"], stiffness: 2.0e3, damping: 0.5}
  - {between: ["left[18]", "right[18]"], stiffness: 2.0e3, damping: 0.5}
  - {between: ["left[19]", "right[19]"], stiffness: 2.0e3, damping: 0.5}
