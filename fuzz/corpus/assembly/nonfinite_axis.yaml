# expect: 9:70: feature 'base.hole'.direction: must be finite
name: nonfinite_axis
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
    features:
      - {name: hole, type: axis, point: [0, 0, 0.05], direction: [0, .nan, 1]}
