# expect: 16:5: contact 'fit': axes 'block.hole' and 'peg.shaft' are not parallel
name: concentric_not_parallel
components:
  - name: block
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
    features: [{name: hole, type: axis, point: [0, 0, 0.05], direction: [0, 0, 1], radius: 0.005}]
  - name: peg
    kind: peg
    mass: 0.05
    shape: {type: cylinder, radius: 0.0048, length: 0.06}
    storage: {xyz: [0.3, 0.3, 0.0]}
    features: [{name: shaft, type: axis, point: [0, 0, 0], direction: [1, 0, 0], radius: 0.0048}]
contacts:
  - {name: fit, type: concentric, a: block.hole, b: peg.shaft}
