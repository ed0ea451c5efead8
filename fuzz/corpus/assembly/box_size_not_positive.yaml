# expect: 7:30: component 'base'.shape.size: every extent must be positive
name: box_size_not_positive
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.0, 0.1]}
