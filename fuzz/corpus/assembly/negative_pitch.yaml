# expect: 18:72: contact 'thread'.pitch: must be positive
name: negative_pitch
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
    features:
      - {name: hole, type: axis, point: [0, 0, 0.05], direction: [0, 0, 1]}
  - name: screw
    kind: screw
    mass: 0.01
    shape: {type: cylinder, radius: 0.003, length: 0.02}
    storage: {xyz: [0.3, 0.3, 0.0]}
    features:
      - {name: shaft, type: axis, point: [0, 0, 0], direction: [0, 0, 1]}
contacts:
  - {name: thread, type: screwed, a: screw.shaft, b: base.hole, pitch: -0.0008, thread_length: 0.008}
