# expect: 7:60 solid[0].material.poisson: Poisson's ratio 0.5 is outside (-1, 0.5)
# schema: reject
# an incompressible solid (lambda infinite): Poisson's ratio must stay below 0.5
duration: 1.0
solid:
  - {name: jelly, lattice: {corner: [0, 0, 0], size: [0.1, 0.1, 0.1], resolution: [2, 2, 2]},
     material: {model: neo_hookean, young: 1.0e5, poisson: 0.5}}
