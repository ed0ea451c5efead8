# expect: 6:11: component 'base'.mass: must not be negative
name: negative_mass
components:
  - name: base
    kind: base
    mass: -2.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
