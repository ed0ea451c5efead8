# expect: 7:20: tool 'fingers'.max_torque_Nm: must be positive
name: gripper_torque_not_positive
tools:
  - name: fingers
    kind: gripper
    rack_pose: {xyz: [0.5, -0.3, 0.0]}
    max_torque_Nm: 0
    mass: 0.3
    max_opening: 0.08
    grip_force_N: 40
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
