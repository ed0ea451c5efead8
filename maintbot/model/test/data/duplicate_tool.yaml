# expect: 5:5: duplicate tool name 'fingers'
name: duplicate_tool
tools:
  - {name: fingers, kind: gripper, rack_pose: {xyz: [0.5, -0.3, 0]}, mass: 0.3, max_opening: 0.08, grip_force_N: 40}
  - {name: fingers, kind: gripper, rack_pose: {xyz: [0.5, -0.2, 0]}, mass: 0.3, max_opening: 0.08, grip_force_N: 40}
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
