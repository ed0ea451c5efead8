# A horizontal shaft carrying a gear and a retaining ring (issue 18, scenario a): the shaft
# stands out of a gearbox housing along +x, the gear (bore Ø 20.4 mm on the Ø 20.0 mm shaft)
# sits against the housing face, and a retaining ring (a lock ring that lets go at 12 N along the
# shaft) holds it there. Disassembly takes the ring and then the gear off along +x, sideways to
# the arm's usual top-down work; assembly slides them back on and pushes the ring home.
name: shaft_gear
description: gear and retaining ring on a horizontal shaft, taken off along x
assembly_pose: {xyz: [0.36, 0.0, 0.0]}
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
    pose: {xyz: [-0.03, 0.0, 0.05]}   # x from -0.0825 to 0.0225, 0.10 m tall
    shape: {type: box, size: [0.105, 0.12, 0.10]}
    features:
      - {name: face, type: plane, point: [0.0525, 0, 0], normal: [1, 0, 0]}
      - {name: shaft_seat, type: axis, point: [0.0525, 0, 0.03], direction: [1, 0, 0],
         radius: 0.010}

  - name: shaft
    kind: base
    mass: 0.40
    pose: {xyz: [0.015, 0.0, 0.08], rpy_deg: [0, 90, 0]}   # axis along +x, x from -0.07 to 0.10
    shape: {type: cylinder, radius: 0.010, length: 0.17}
    features:
      - {name: axis, type: axis, point: [0, 0, 0], direction: [0, 0, 1], radius: 0.010}

  # A wide spur gear (30 mm face): the fingers (24 mm wide) take it by its rim, clear of the
  # housing face and of the ring.
  - name: gear
    kind: part
    mass: 0.65
    pose: {xyz: [0.0375, 0.0, 0.08], rpy_deg: [0, 90, 0]}   # faces at x 0.0225 and 0.0525
    shape: {type: cylinder, radius: 0.030, length: 0.030}
    features:
      - {name: bore, type: axis, point: [0, 0, 0], direction: [0, 0, 1], radius: 0.0102}
      - {name: back, type: plane, point: [0, 0, -0.015], normal: [0, 0, -1]}
      - {name: front, type: plane, point: [0, 0, 0.015], normal: [0, 0, 1]}
    grasps:
      # From above, the fingers closing across the shaft on the rim at the axis' height.
      - {name: rim, pose: {xyz: [0, 0, 0], rpy_deg: [0, 90, 0]}}
    markers: [[-0.030, 0.008, 0.008], [-0.030, -0.008, 0.008], [-0.030, -0.008, -0.008],
              [-0.030, 0.008, -0.008]]
    storage: {xyz: [0.40, -0.30, 0.05], rpy_deg: [0, 90, 0]}   # lying in a V holder

  # A retaining ring as wide as the fingers (a spring lock ring on the shaft, 30 mm long) that
  # lets go at 12 N along the shaft.
  - name: retaining_ring
    kind: part
    mass: 0.05
    pose: {xyz: [0.0675, 0.0, 0.08], rpy_deg: [0, 90, 0]}   # faces at x 0.0525 and 0.0825
    shape: {type: cylinder, radius: 0.016, length: 0.030}
    features:
      - {name: bore, type: axis, point: [0, 0, 0], direction: [0, 0, 1], radius: 0.0102}
      - {name: back, type: plane, point: [0, 0, -0.015], normal: [0, 0, -1]}
    grasps:
      - {name: rim, pose: {xyz: [0, 0, 0], rpy_deg: [0, 90, 0]}}
    markers: [[-0.016, 0.005, 0.008], [-0.016, -0.005, 0.008], [-0.016, -0.005, -0.008],
              [-0.016, 0.005, -0.008]]
    storage: {xyz: [0.30, -0.30, 0.03], rpy_deg: [0, 90, 0]}

contacts:
  - {name: shaft_in_housing, type: concentric, a: shaft.axis, b: housing.shaft_seat}
  - {name: gear_on_shaft, type: concentric, a: gear.bore, b: shaft.axis}
  - {name: gear_on_housing, type: planar, a: gear.back, b: housing.face}
  - {name: ring_on_shaft, type: concentric, a: retaining_ring.bore, b: shaft.axis,
     retention_force_N: 12}
  - {name: ring_on_gear, type: planar, a: retaining_ring.back, b: gear.front}
