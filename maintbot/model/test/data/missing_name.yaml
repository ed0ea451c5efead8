# expect: 4:5: component: missing field 'name'
name: missing_name
components:
  - kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
