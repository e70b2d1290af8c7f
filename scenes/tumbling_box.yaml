# yaml-language-server: $schema=../schemas/scene.schema.json
# The intermediate-axis (Dzhanibekov) flip: a box spun about its middle
# principal axis (body y, I_xx < I_yy < I_zz) with a small perturbation turns
# over every few seconds while its angular momentum stays fixed in space.
name: tumbling_box
duration: 20.0
solver: {integrator: dopri5, rtol: 1.0e-9, atol: 1.0e-12}
output: {rate: 60}
rigid_bodies:
  - name: box
    shape: box
    size: [0.3, 0.2, 0.1]          # full edge lengths [m]; I_xx < I_yy < I_zz
    density: 700.0                 # [kg/m^3]: 4.2 kg
    position: [0, 0, 1]
    angular_velocity: [0.01, 5.0, 0.01]   # [rad/s], world frame = body frame at t = 0
