# expect: 22:5: contact 'screw_thread' between 'screw' and 'block': 'screw.shaft' is 5.000 mm off the axis of 'block.thread', not coaxial (tolerance 0.500 mm)
# Issue 19, item 6: a screw 5 mm off its hole's axis (the screw at x = 5 mm, the threaded hole
# at x = 0) is a geometric error at the screwed contact.
name: screw_off_axis
components:
  - name: block
    kind: base
    mass: 1.0
    pose: {xyz: [0, 0, 0.02]}
    shape: {type: box, size: [0.06, 0.06, 0.04]}
    features:
      - {name: thread, type: axis, point: [0, 0, 0.02], direction: [0, 0, 1], radius: 0.002}
  - name: screw
    kind: screw
    mass: 0.005
    pose: {xyz: [0.005, 0, 0.045]}
    shape: {type: cylinder, radius: 0.0035, length: 0.026}
    storage: {xyz: [0.3, 0.3, 0.013]}
    features: [{name: shaft, type: axis, point: [0, 0, 0], direction: [0, 0, 1], radius: 0.002}]
contacts:
  # M4 x 0.7, 8 mm of the 26 mm screw in the block (its top at z = 40 mm)
  - {name: screw_thread, type: screwed, a: screw.shaft, b: block.thread, pitch: 0.0007,
     thread_length: 0.008}
