# expect: 16:46: contact 'c1'.b: component 'lid' has no feature 'bottom'
name: missing_feature
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
    features:
      - {name: top, type: plane, point: [0, 0, 0.05], normal: [0, 0, 1]}
  - name: lid
    kind: part
    mass: 0.1
    shape: {type: box, size: [0.1, 0.1, 0.01]}
    storage: {xyz: [0.3, 0.3, 0.0]}
contacts:
  - {name: c1, type: planar, a: base.top, b: lid.bottom}
