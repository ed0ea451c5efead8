# expect: 2:7: name: wrong type, expected a string
name: [not, a, string]
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
