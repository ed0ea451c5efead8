# expect: 5:11: component 'base'.kind: unknown value 'bolt'
name: unknown_enum
components:
  - name: base
    kind: bolt
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
