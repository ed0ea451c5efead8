# expect: 10:9: duplicate feature name 'top'
name: duplicate_feature
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
    features:
      - {name: top, type: plane, point: [0, 0, 0.05], normal: [0, 0, 1]}
      - {name: top, type: plane, point: [0, 0, -0.05], normal: [0, 0, -1]}
