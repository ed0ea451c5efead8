# expect: 20:5: contact 'screw_thread' between 'screw' and 'block': thread_length 500.000 mm is longer than screw 'screw' is along the axis (26.000 mm; tolerance 0.500 mm)
# Issue 19, item 6: a 0.5 m thread on a 26 mm screw is a geometric error at the screwed contact.
name: thread_longer_than_screw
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
    pose: {xyz: [0, 0, 0.045]}
    shape: {type: cylinder, radius: 0.0035, length: 0.026}
    storage: {xyz: [0.3, 0.3, 0.013]}
    features: [{name: shaft, type: axis, point: [0, 0, 0], direction: [0, 0, 1], radius: 0.002}]
contacts:
  - {name: screw_thread, type: screwed, a: screw.shaft, b: block.thread, pitch: 0.0007,
     thread_length: 0.5}
