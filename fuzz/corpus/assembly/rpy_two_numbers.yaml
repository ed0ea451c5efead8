# expect: 3:45: assembly_pose.rpy_deg: wrong type, expected a list of three numbers
name: rpy_two_numbers
assembly_pose: {xyz: [0.45, 0, 0], rpy_deg: [0, 90]}
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
