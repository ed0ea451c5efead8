# expect: 9:100: feature 'base.hole': the chamfer (0.012 m) must be smaller than the radius (0.01 m)
name: chamfer_too_large
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
    features:
      - {name: hole, type: axis, point: [0, 0, 0.05], direction: [0, 0, 1], radius: 0.01, chamfer: 0.012}
