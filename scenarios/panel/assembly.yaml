# Application 2: a steel cover plate (200 x 60 x 6 mm) on a housing rail, held by two M5 screws
# (pitch 0.8 mm, 8 mm of thread in the housing). The plate overhangs the 40 mm rail by 10 mm on
# each side, which is where the gripper fingers take it.
name: panel
description: plate held by two M5 screws on a housing rail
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
  - name: housing
    kind: base
    mass: 4.0
    pose: {xyz: [0.0, 0.0, 0.025]}
    shape: {type: box, size: [0.26, 0.04, 0.05]}
    features:
      - {name: top, type: plane, point: [0, 0, 0.025], normal: [0, 0, 1]}
      - {name: thread_1, type: axis, point: [0.08, 0, 0.025], direction: [0, 0, 1], radius: 0.0025}
      - {name: thread_2, type: axis, point: [-0.08, 0, 0.025], direction: [0, 0, 1], radius: 0.0025}

  - name: plate
    kind: cover
    mass: 0.565
    pose: {xyz: [0.0, 0.0, 0.053]}
    shape: {type: box, size: [0.20, 0.06, 0.006]}
    features:
      - {name: bottom, type: plane, point: [0, 0, -0.003], normal: [0, 0, -1]}
      - {name: top, type: plane, point: [0, 0, 0.003], normal: [0, 0, 1]}
      - {name: hole_1, type: axis, point: [0.08, 0, 0], direction: [0, 0, 1], radius: 0.0028}
      - {name: hole_2, type: axis, point: [-0.08, 0, 0], direction: [0, 0, 1], radius: 0.0028}
    grasps:
      - {name: middle, pose: {xyz: [0, 0, 0.0], rpy_deg: [180, 0, 0]}}
    markers: [[0.09, 0.025, 0.003], [-0.09, 0.025, 0.003], [-0.09, -0.025, 0.003],
              [0.09, -0.025, 0.003]]
    # On a post 20 mm high: the fingers reach 15 mm below the TCP and take the plate by its sides.
    storage: {xyz: [0.45, -0.32, 0.023]}

  - name: screw_1
    kind: screw
    mass: 0.004
    pose: {xyz: [0.08, 0.0, 0.051]}   # head on the plate, 8 mm of thread in the housing
    shape: {type: cylinder, radius: 0.0042, length: 0.018}
    features:
      - {name: shaft, type: axis, point: [0, 0, 0], direction: [0, 0, 1], radius: 0.0025}
      - {name: head_bottom, type: plane, point: [0, 0, 0.005], normal: [0, 0, -1]}
    grasps:
      - {name: head, pose: {xyz: [0, 0, 0.009], rpy_deg: [180, 0, 0]}}
    markers: [[0.003, 0.003, 0.009], [-0.003, 0.003, 0.009], [-0.003, -0.003, 0.009],
              [0.003, -0.003, 0.009]]
    storage: {xyz: [0.30, -0.28, 0.009]}

  - name: screw_2
    kind: screw
    mass: 0.004
    pose: {xyz: [-0.08, 0.0, 0.051]}
    shape: {type: cylinder, radius: 0.0042, length: 0.018}
    features:
      - {name: shaft, type: axis, point: [0, 0, 0], direction: [0, 0, 1], radius: 0.0025}
      - {name: head_bottom, type: plane, point: [0, 0, 0.005], normal: [0, 0, -1]}
    grasps:
      - {name: head, pose: {xyz: [0, 0, 0.009], rpy_deg: [180, 0, 0]}}
    markers: [[0.003, 0.003, 0.009], [-0.003, 0.003, 0.009], [-0.003, -0.003, 0.009],
              [0.003, -0.003, 0.009]]
    storage: {xyz: [0.33, -0.28, 0.009]}

contacts:
  - {name: plate_on_housing, type: planar, a: plate.bottom, b: housing.top}
  - {name: screw_1_thread, type: screwed, a: screw_1.shaft, b: housing.thread_1, pitch: 0.0008,
     thread_length: 0.008}
  - {name: screw_1_head, type: planar, a: screw_1.head_bottom, b: plate.top}
  - {name: screw_1_bore, type: concentric, a: screw_1.shaft, b: plate.hole_1}
  - {name: screw_2_thread, type: screwed, a: screw_2.shaft, b: housing.thread_2, pitch: 0.0008,
     thread_length: 0.008}
  - {name: screw_2_head, type: planar, a: screw_2.head_bottom, b: plate.top}
  - {name: screw_2_bore, type: concentric, a: screw_2.shaft, b: plate.hole_2}
