# expect: 29:5: contact 'cover_on_gasket' between 'cover' and 'gasket': planes 'cover.bottom' and 'gasket.top' are 10.000 mm apart, a gap (tolerance 0.500 mm)
# Issue 19, item 6: a cover floating 10 mm above its gasket (the cover's bottom at z = 12 mm,
# the gasket's top at 2 mm) is a geometric error at the contact. With a gripper, a grasp and
# markers, so that `maintbot plan` and `program` can go on with --lenient.
name: cover_above_gasket
assembly_pose: {xyz: [0.45, 0, 0]}
tools:
  - {name: gripper, kind: gripper, rack_pose: {xyz: [0.1, 0.42, 0.05], rpy_deg: [180, 0, -103]},
     mass: 0.8, max_opening: 0.1, grip_force_N: 60}
components:
  - name: gasket
    kind: base
    mass: 0.05
    pose: {xyz: [0, 0, 0.001]}
    shape: {type: box, size: [0.1, 0.1, 0.002]}
    features:
      - {name: top, type: plane, point: [0, 0, 0.001], normal: [0, 0, 1]}
  - name: cover
    kind: cover
    mass: 0.2
    pose: {xyz: [0, 0, 0.015]}
    shape: {type: box, size: [0.06, 0.06, 0.006]}
    storage: {xyz: [0.45, -0.3, 0.003]}
    features: [{name: bottom, type: plane, point: [0, 0, -0.003], normal: [0, 0, -1]}]
    grasps: [{name: middle, pose: {rpy_deg: [180, 0, 0]}}]
    markers: [[0.025, 0.025, 0.003], [-0.025, 0.025, 0.003], [-0.025, -0.025, 0.003],
              [0.025, -0.025, 0.003]]
contacts:
  - {name: cover_on_gasket, type: planar, a: cover.bottom, b: gasket.top}
