# expect: 4:26: tool 'wrench'.kind: unknown value 'wrench' (expected one of gripper, screwdriver)
name: unknown_tool_kind
tools:
  - {name: wrench, kind: wrench, rack_pose: {xyz: [0.5, -0.3, 0.0]}, mass: 0.3}
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
