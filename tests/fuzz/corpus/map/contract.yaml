landmarks:
  - id: 17
    family: ir3x3
    x: 12.0
    y: 3.5
    z: 6.0
    yaw_deg: 90.0
    pitch: 0.10
  - {id: 42, family: circle4x4, x: 14.0, y: 3.5, z: 6.0, yaw_deg: 0.0, side: 0.30}
