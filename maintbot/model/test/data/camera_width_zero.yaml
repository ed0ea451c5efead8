# expect: 3:17: camera.width: wrong type, expected a positive integer
name: camera_width_zero
camera: {width: 0, height: 240, fx: 300, fy: 300, cx: 160, cy: 120}
components:
  - name: base
    kind: base
    mass: 1.0
    shape: {type: box, size: [0.1, 0.1, 0.1]}
