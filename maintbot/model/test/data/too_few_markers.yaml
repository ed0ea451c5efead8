# expect: 9:14: component 'lid'.markers: 3 points given; visual servoing needs at least four
name: too_few_markers
components:
  - name: lid
    kind: part
    mass: 0.1
    shape: {type: box, size: [0.1, 0.1, 0.01]}
    storage: {xyz: [0.3, 0.3, 0.0]}
    markers: [[0.04, 0.04, 0.005], [-0.04, 0.04, 0.005], [-0.04, -0.04, 0.005]]
