# expect: 3:33: assembly_pose.rpy_deg: 1e+308 degrees is out of range
name: rpy_out_of_range
assembly_pose: {rpy_deg: [0, 0, 1.0e308]}
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
