# Application 3: the screwed cap of a cooling-lubricant tank. The 70 mm cap runs on a coarse
# thread (pitch 3 mm, 6 mm engaged: two turns). A friction grasp turns it at most 3 rad at a time
# (less on a wrist with a narrower range), so the gripper unscrews it in repeated
# grasp-turn-release strokes.
name: cooling_lubricant
description: screwed cap on a cooling-lubricant tank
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
    # The wrist turns a gripped cap with at most this torque, below what the 60 N grip
    # transmits on the 35 mm cap (2 pads × 60 N × 0.035 m × μ 1 = 4.2 N·m): a seized cap stops
    # the stroke as a torque limit, as a screwdriver's clutch does.
    max_torque_Nm: 3.0
  - name: screwdriver
    kind: screwdriver
    rack_pose: {xyz: [0.22, 0.42, 0.05], rpy_deg: [180, 0, -118]}
    mass: 0.60
    max_torque_Nm: 3.0

components:
  - name: tank
    kind: base
    mass: 12.0
    pose: {xyz: [0.0, 0.0, 0.06]}
    shape: {type: cylinder, radius: 0.12, length: 0.12}
    features:
      - {name: top, type: plane, point: [0, 0, 0.06], normal: [0, 0, 1]}
      - {name: neck, type: axis, point: [0, 0, 0.06], direction: [0, 0, 1], radius: 0.033}
    markers: [[0.08, 0.08, 0.06], [-0.08, 0.08, 0.06], [-0.08, -0.08, 0.06], [0.08, -0.08, 0.06]]

  - name: cap
    kind: cover
    mass: 0.09
    pose: {xyz: [0.0, 0.0, 0.135]}
    shape: {type: cylinder, radius: 0.035, length: 0.03}
    features:
      - {name: thread, type: axis, point: [0, 0, 0], direction: [0, 0, 1], radius: 0.033}
      - {name: bottom, type: plane, point: [0, 0, -0.015], normal: [0, 0, -1]}
    grasps:
      - {name: rim, pose: {xyz: [0, 0, 0.005], rpy_deg: [180, 0, 0]}}
    markers: [[0.02, 0.02, 0.015], [-0.02, 0.02, 0.015], [-0.02, -0.02, 0.015],
              [0.02, -0.02, 0.015]]
    storage: {xyz: [0.40, -0.30, 0.015]}

contacts:
  - {name: cap_thread, type: screwed, a: cap.thread, b: tank.neck, pitch: 0.003,
     thread_length: 0.006}
  - {name: cap_seat, type: planar, a: cap.bottom, b: tank.top}
