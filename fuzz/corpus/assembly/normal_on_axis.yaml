# expect: 9:63: feature 'base.hole': an axis feature takes 'direction', not 'normal'
name: normal_on_axis
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
    features:
      - {name: hole, type: axis, point: [0, 0, 0.05], normal: [0, 0, 1]}
