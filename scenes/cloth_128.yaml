# yaml-language-server: $schema=../schemas/scene.schema.json
# The benchmark cloth: 128 x 128 particles (10 g each) over 1 m, structural and
# shear springs of 1000 N/m, hanging from its top edge, dt = 1/960 s
# (tools/bench/cloth_bench.cpp runs the same sheet). Try
#   physim run scenes/cloth_128.yaml --set solver.integrator=symplectic_euler
# for the explicit spring pass, or --threads 1 / 2 to compare (same bits).
name: cloth_128
duration: 0.25
solver: {integrator: xpbd, dt: 1.0416666666666667e-3, substeps: 1, iterations: 4}
output: {rate: 20}
gravity: [0, 0, -9.81]
cloth:
  - name: sheet
    corner: [0, 0, 0]
    size: [1, 1]
    resolution: [128, 128]
    axes: [[1, 0, 0], [0, 0, 1]]
    mass: 163.84
    stiffness: {stretch: 1000, shear: 1000}
    damping: 0.01
    pin: [top_edge]
