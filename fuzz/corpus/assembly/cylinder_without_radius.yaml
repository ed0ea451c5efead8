# expect: 7:12: component 'pin'.shape: missing field 'radius'
name: cylinder_without_radius
components:
  - name: pin
    kind: base
    mass: 0.01
    shape: {type: cylinder, length: 0.02}
