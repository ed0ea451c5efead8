# expect: 3:48: uncertainty.rotation_deg: must not be negative (got -2)
name: negative_uncertainty
uncertainty: {position_m: 0.005, rotation_deg: -2}
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
