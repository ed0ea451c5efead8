# expect: 9:63: feature 'base.top'.normal: zero vector
name: zero_normal
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
    features:
      - {name: top, type: plane, point: [0, 0, 0.05], normal: [0, 0, 0]}
