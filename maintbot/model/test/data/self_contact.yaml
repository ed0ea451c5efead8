# expect: 18:5: contact 'c1': a component cannot be in contact with itself
name: self_contact
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
    features:
      - {name: top, type: plane, point: [0, 0, 0.05], normal: [0, 0, 1]}
      - {name: bottom, type: plane, point: [0, 0, -0.05], normal: [0, 0, -1]}
  - name: lid
    kind: part
    mass: 0.1
    shape: {type: box, size: [0.1, 0.1, 0.01]}
    storage: {xyz: [0.3, 0.3, 0.0]}
    features: [{name: bottom, type: plane, point: [0, 0, -0.005], normal: [0, 0, -1]}]
contacts:
  - {name: c1, type: planar, a: base.top, b: base.bottom}
