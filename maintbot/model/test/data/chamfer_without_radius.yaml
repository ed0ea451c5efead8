# expect: 9:86: feature 'base.hole': only axis features with a 'radius' take a 'chamfer'
name: chamfer_without_radius
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
    features:
      - {name: hole, type: axis, point: [0, 0, 0.05], direction: [0, 0, 1], chamfer: 0.001}
