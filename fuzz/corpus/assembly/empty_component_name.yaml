# expect: 4:5: component without a name
name: empty_component_name
components:
  - name: ""
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
