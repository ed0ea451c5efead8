# Application 4: exchange of a pneumatic valve block (80 x 50 x 50 mm) on a manifold. Two M4
# screws (pitch 0.7 mm, 8 mm of thread in the manifold) pass through the block, and an air hose
# plug (Ø 8 mm, held by a 15 N push-in retention) sits in the block's top port. The hose must
# come out before the block can be lifted.
name: valve
description: valve block on a manifold, two M4 screws and a push-in air hose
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
  - name: manifold
    kind: base
    mass: 3.0
    pose: {xyz: [0.0, 0.0, 0.02]}
    shape: {type: box, size: [0.24, 0.16, 0.04]}
    features:
      - {name: top, type: plane, point: [0, 0, 0.02], normal: [0, 0, 1]}
      - {name: thread_1, type: axis, point: [0.03, 0, 0.02], direction: [0, 0, 1], radius: 0.002}
      - {name: thread_2, type: axis, point: [-0.03, 0, 0.02], direction: [0, 0, 1], radius: 0.002}

  - name: valve
    kind: part
    mass: 0.50
    pose: {xyz: [0.0, 0.0, 0.065]}
    shape: {type: box, size: [0.08, 0.05, 0.05]}
    features:
      - {name: bottom, type: plane, point: [0, 0, -0.025], normal: [0, 0, -1]}
      - {name: top, type: plane, point: [0, 0, 0.025], normal: [0, 0, 1]}
      - {name: bore_1, type: axis, point: [0.03, 0, 0], direction: [0, 0, 1], radius: 0.0022}
      - {name: bore_2, type: axis, point: [-0.03, 0, 0], direction: [0, 0, 1], radius: 0.0022}
      - {name: port, type: axis, point: [0, 0, 0.025], direction: [0, 0, 1], radius: 0.004}
    grasps:
      - {name: body, pose: {xyz: [0, 0, 0.015], rpy_deg: [180, 0, 0]}}
    markers: [[0.035, 0.02, 0.025], [-0.035, 0.02, 0.025], [-0.035, -0.02, 0.025],
              [0.035, -0.02, 0.025]]
    storage: {xyz: [0.45, -0.30, 0.025]}

  - name: screw_1
    kind: screw
    mass: 0.008
    pose: {xyz: [0.03, 0.0, 0.063]}   # head on the block top, 8 mm of thread in the manifold
    shape: {type: cylinder, radius: 0.0035, length: 0.062}
    features:
      - {name: shaft, type: axis, point: [0, 0, 0], direction: [0, 0, 1], radius: 0.002}
      - {name: head_bottom, type: plane, point: [0, 0, 0.027], normal: [0, 0, -1]}
    grasps:
      - {name: head, pose: {xyz: [0, 0, 0.031], rpy_deg: [180, 0, 0]}}
    markers: [[0.0025, 0.0025, 0.031], [-0.0025, 0.0025, 0.031], [-0.0025, -0.0025, 0.031],
              [0.0025, -0.0025, 0.031]]
    storage: {xyz: [0.30, -0.28, 0.031]}

  - name: screw_2
    kind: screw
    mass: 0.008
    pose: {xyz: [-0.03, 0.0, 0.063]}
    shape: {type: cylinder, radius: 0.0035, length: 0.062}
    features:
      - {name: shaft, type: axis, point: [0, 0, 0], direction: [0, 0, 1], radius: 0.002}
      - {name: head_bottom, type: plane, point: [0, 0, 0.027], normal: [0, 0, -1]}
    grasps:
      - {name: head, pose: {xyz: [0, 0, 0.031], rpy_deg: [180, 0, 0]}}
    markers: [[0.0025, 0.0025, 0.031], [-0.0025, 0.0025, 0.031], [-0.0025, -0.0025, 0.031],
              [0.0025, -0.0025, 0.031]]
    storage: {xyz: [0.33, -0.28, 0.031]}

  - name: hose
    kind: hose
    mass: 0.05
    pose: {xyz: [0.0, 0.0, 0.103]}   # plug 12 mm deep in the port, 38 mm above the block
    shape: {type: cylinder, radius: 0.006, length: 0.05}
    features:
      - {name: plug, type: axis, point: [0, 0, 0], direction: [0, 0, 1], radius: 0.004}
      - {name: shoulder, type: plane, point: [0, 0, -0.013], normal: [0, 0, -1]}
    grasps:
      - {name: sleeve, pose: {xyz: [0, 0, 0.01], rpy_deg: [180, 0, 0]}}
    markers: [[0.004, 0.004, 0.025], [-0.004, 0.004, 0.025], [-0.004, -0.004, 0.025],
              [0.004, -0.004, 0.025]]
    storage: {xyz: [0.30, -0.20, 0.025]}

contacts:
  - {name: valve_on_manifold, type: planar, a: valve.bottom, b: manifold.top}
  - {name: screw_1_thread, type: screwed, a: screw_1.shaft, b: manifold.thread_1, pitch: 0.0007,
     thread_length: 0.008}
  - {name: screw_1_head, type: planar, a: screw_1.head_bottom, b: valve.top}
  - {name: screw_1_bore, type: concentric, a: screw_1.shaft, b: valve.bore_1}
  - {name: screw_2_thread, type: screwed, a: screw_2.shaft, b: manifold.thread_2, pitch: 0.0007,
     thread_length: 0.008}
  - {name: screw_2_head, type: planar, a: screw_2.head_bottom, b: valve.top}
  - {name: screw_2_bore, type: concentric, a: screw_2.shaft, b: valve.bore_2}
  - {name: hose_in_port, type: concentric, a: hose.plug, b: valve.port, retention_force_N: 15}
  - {name: hose_shoulder, type: planar, a: hose.shoulder, b: valve.top}
