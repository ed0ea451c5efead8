# expect: 6:11: component 'base'.mass: wrong type, expected a number
name: wrong_type
components:
  - name: base
    kind: base
    mass: heavy
    shape: {type: box, size: [0.1, 0.1, 0.1]}
