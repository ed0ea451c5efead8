# expect: 9:82: feature 'base.top': only axis features take a 'radius'
name: radius_on_plane
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
    features:
      - {name: top, type: plane, point: [0, 0, 0.05], normal: [0, 0, 1], radius: 0.01}
