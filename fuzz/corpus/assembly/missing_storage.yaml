# expect: 4:5: component 'lid': missing field 'storage'
name: missing_storage
components:
  - name: lid
    kind: part
    mass: 0.1
    shape: {type: box, size: [0.1, 0.1, 0.01]}
