# expect: 4:5: tool 'fingers': missing field 'grip_force_N'
name: gripper_without_force
tools:
  - {name: fingers, kind: gripper, rack_pose: {xyz: [0.5, -0.3, 0.0]}, mass: 0.3, max_opening: 0.08}
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
