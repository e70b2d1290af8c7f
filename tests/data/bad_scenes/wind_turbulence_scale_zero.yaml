# expect: 7:42 fields[0].turbulence.scale: must be > 0 (got 0)
# schema: reject
# turbulence with no wavelength
duration: 1.0
fields:
  - {type: wind, drag: 0.5,
     turbulence: {amplitude: 1.0, scale: 0, seed: 1}}
