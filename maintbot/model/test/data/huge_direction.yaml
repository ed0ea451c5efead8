# expect: 9:9: feature 'base.hole': direction must be a finite unit vector
name: huge_direction
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
    features:
      - {name: hole, type: axis, point: [0, 0, 0.05], direction: [1.0e308, 1.0e308, 0]}
