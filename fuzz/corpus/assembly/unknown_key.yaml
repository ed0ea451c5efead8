# expect: 7:5: unknown key 'colour'
name: unknown_key
components:
  - name: base
    kind: base
    mass: 1.0
    colour: red
    shape: {type: box, size: [0.1, 0.1, 0.1]}
