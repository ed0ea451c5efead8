# expect: 17:5: contact 'c1': a screwed contact cannot use the plane feature 'top'
name: wrong_feature_for_contact
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
    features:
      - {name: top, type: plane, point: [0, 0, 0.05], normal: [0, 0, 1]}
  - name: screw
    kind: screw
    mass: 0.01
    shape: {type: cylinder, radius: 0.003, length: 0.02}
    storage: {xyz: [0.3, 0.3, 0.0]}
    features: [{name: shaft, type: axis, point: [0, 0, 0], direction: [0, 0, 1]}]
contacts:
  - {name: c1, type: screwed, a: screw.shaft, b: base.top, pitch: 0.0008, thread_length: 0.008}
