# expect: 8:63 constraints[0].to: give either `point` (a world point) or `to` (a second end), not both
# schema: reject
# a pin with both a world point and a second end
duration: 1.0
rigid_bodies: [{name: a, shape: box, size: [1, 1, 1], mass: 1, position: [0, 0, 0]},
               {name: b, shape: box, size: [1, 1, 1], mass: 1, position: [1, 0, 0]}]
constraints:
  - {type: pin, particle: {body: a, anchor: [0.5, 0, 0]}, to: {body: b, anchor: [-0.5, 0, 0]}, point: [0.5, 0, 0]}
