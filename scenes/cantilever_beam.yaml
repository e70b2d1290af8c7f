# yaml-language-server: $schema=../schemas/scene.schema.json
# A cantilever: a 1 m x 0.1 m x 0.1 m corotated finite-element beam (16 x 2 x 2
# cells of 6 tetrahedra, E = 5e7 Pa, nu = 0.3, 1000 kg/m^3) clamped at x = 0,
# released straight under gravity. It sags and rings down (Kelvin-Voigt damping
# beta = 2e-3 s) to its static deflection under implicit_euler at 10 ms steps,
# far above the explicit methods' stable step (~1e-4 s here). Euler-Bernoulli:
# q L^4 / (8 E I) = 2.9 cm at the tip (q = rho g A, I = b h^3 / 12); two linear
# tetrahedra across the thickness are stiffer in bending than the continuum
# (shear locking), so the lattice's tip settles higher: measured 1.38 cm below
# its start by t = 1 s (after a first swing to 2.1 cm).
name: cantilever_beam
duration: 1.0
solver: {integrator: implicit_euler, dt: 1.0e-2}
output: {rate: 50}
gravity: [0, 0, -9.81]
solid:
  - name: beam
    lattice: {corner: [0, -0.05, 0.95], size: [1.0, 0.1, 0.1], resolution: [16, 2, 2]}
    density: 1000.0
    material: {model: corotated, young: 5.0e7, poisson: 0.3, damping: 2.0e-3}
    pin: {region: {min: [0, -1, 0], max: [0, 1, 2]}}
