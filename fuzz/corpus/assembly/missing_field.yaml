# expect: 4:5: component 'base': missing field 'mass'
name: missing_field
components:
  - name: base
    kind: base
    shape: {type: box, size: [0.1, 0.1, 0.1]}
