# Two plates on a frame, each with a tab lying over the other: plate_a is held down by plate_b's
# tab and plate_b by plate_a's, so neither can leave first. The planner must report both plates
# and the three contacts that hold each (planning error, exit 2 in the CLI).
name: interlocked
description: two plates whose tabs overlap each other
tools:
  - {name: gripper, kind: gripper, rack_pose: {xyz: [0.10, 0.42, 0.05]}, mass: 0.8,
     max_opening: 0.1, grip_force_N: 60}
components:
  - name: frame
    kind: base
    mass: 2.0
    pose: {xyz: [0.4, 0, 0.01]}
    shape: {type: box, size: [0.3, 0.2, 0.02]}
    features:
      - {name: top, type: plane, point: [0, 0, 0.01], normal: [0, 0, 1]}
  - name: plate_a
    kind: part
    mass: 0.2
    pose: {xyz: [0.35, 0, 0.025]}
    shape: {type: box, size: [0.1, 0.1, 0.01]}
    features:
      - {name: bottom, type: plane, point: [0, 0, -0.005], normal: [0, 0, -1]}
      - {name: top, type: plane, point: [0, 0, 0.005], normal: [0, 0, 1]}
      - {name: tab_bottom, type: plane, point: [0.06, 0, 0.005], normal: [0, 0, -1]}
    storage: {xyz: [0.4, -0.3, 0.005]}
  - name: plate_b
    kind: part
    mass: 0.2
    pose: {xyz: [0.45, 0, 0.025]}
    shape: {type: box, size: [0.1, 0.1, 0.01]}
    features:
      - {name: bottom, type: plane, point: [0, 0, -0.005], normal: [0, 0, -1]}
      - {name: top, type: plane, point: [0, 0, 0.005], normal: [0, 0, 1]}
      - {name: tab_bottom, type: plane, point: [-0.06, 0, 0.005], normal: [0, 0, -1]}
    storage: {xyz: [0.5, -0.3, 0.005]}
contacts:
  - {name: a_on_frame, type: planar, a: plate_a.bottom, b: frame.top}
  - {name: b_on_frame, type: planar, a: plate_b.bottom, b: frame.top}
  - {name: a_tab_over_b, type: planar, a: plate_a.tab_bottom, b: plate_b.top}
  - {name: b_tab_over_a, type: planar, a: plate_b.tab_bottom, b: plate_a.top}
