# Application 1 of the paper's section VII: an aluminium peg (Ø 20.0 mm) in a bored block
# (Ø 20.4 mm, 40 mm deep): 0.4 mm diametral clearance. Disassembly pulls the peg along the hole
# axis; assembly inserts it again under force control.
name: peg_in_hole
description: peg in a bored block, 0.4 mm diametral clearance
assembly_pose: {xyz: [0.45, 0.0, 0.0]}
camera: {width: 320, height: 240, fx: 300, fy: 300, cx: 160, cy: 120, rate_hz: 20}
uncertainty: {position_m: 0.003, rotation_deg: 2.0}

tools:
  - name: gripper
    kind: gripper
    rack_pose: {xyz: [0.10, 0.42, 0.05], rpy_deg: [180, 0, -103]}
    mass: 0.80
    max_opening: 0.10
    grip_force_N: 60
  - name: screwdriver
    kind: screwdriver
    rack_pose: {xyz: [0.22, 0.42, 0.05], rpy_deg: [180, 0, -118]}
    mass: 0.60
    max_torque_Nm: 3.0

components:
  - name: block
    kind: base
    mass: 1.6
    pose: {xyz: [0.0, 0.0, 0.03]}
    shape: {type: box, size: [0.10, 0.10, 0.06]}
    features:
      - {name: top, type: plane, point: [0, 0, 0.03], normal: [0, 0, 1]}
      - {name: hole, type: axis, point: [0, 0, 0.03], direction: [0, 0, 1], radius: 0.0102,
         chamfer: 0.0015}
      - {name: hole_bottom, type: plane, point: [0, 0, -0.01], normal: [0, 0, 1]}
    markers: [[0.03, 0.03, 0.03], [-0.03, 0.03, 0.03], [-0.03, -0.03, 0.03], [0.03, -0.03, 0.03]]

  - name: peg
    kind: peg
    mass: 0.068
    pose: {xyz: [0.0, 0.0, 0.06]}   # 40 mm in the hole, 40 mm above the block
    shape: {type: cylinder, radius: 0.0100, length: 0.08}
    features:
      - {name: shaft, type: axis, point: [0, 0, 0], direction: [0, 0, 1], radius: 0.0100}
      - {name: bottom, type: plane, point: [0, 0, -0.04], normal: [0, 0, -1]}
      - {name: top, type: plane, point: [0, 0, 0.04], normal: [0, 0, 1]}
    grasps:
      - {name: top, pose: {xyz: [0, 0, 0.025], rpy_deg: [180, 0, 0]}}
    markers: [[0.006, 0.006, 0.04], [-0.006, 0.006, 0.04], [-0.006, -0.006, 0.04],
              [0.006, -0.006, 0.04]]
    storage: {xyz: [0.40, -0.30, 0.04]}

contacts:
  - {name: peg_in_bore, type: concentric, a: peg.shaft, b: block.hole}
  - {name: peg_on_bottom, type: planar, a: peg.bottom, b: block.hole_bottom}
