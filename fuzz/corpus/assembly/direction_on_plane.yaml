# expect: 9:66: feature 'base.top': a plane feature takes 'normal', not 'direction'
name: direction_on_plane
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
    features:
      - {name: top, type: plane, point: [0, 0, 0.05], direction: [0, 0, 1]}
