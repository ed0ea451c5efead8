# expect: 4:5: tool 'driver': missing field 'max_torque_Nm'
name: screwdriver_without_torque
tools:
  - {name: driver, kind: screwdriver, rack_pose: {xyz: [0.5, -0.3, 0.0]}, mass: 0.3}
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
