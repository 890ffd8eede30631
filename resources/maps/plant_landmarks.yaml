# Ceiling landmarks of the default cutting bay (ir3x3), above the robot's lane along the
# guide fence: one every 2.5 m from x = 0 to 62.5 m, 6.0 m above the floor, pitch 0.10 m.
# IDs run 1..26; the yaw alternates so that neighbours are told apart by eye too.
landmarks:
  - {id: 1, family: ir3x3, x: 0.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 2, family: ir3x3, x: 2.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 3, family: ir3x3, x: 5.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 4, family: ir3x3, x: 7.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 5, family: ir3x3, x: 10.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 6, family: ir3x3, x: 12.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 7, family: ir3x3, x: 15.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 8, family: ir3x3, x: 17.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 9, family: ir3x3, x: 20.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 10, family: ir3x3, x: 22.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 11, family: ir3x3, x: 25.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 12, family: ir3x3, x: 27.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 13, family: ir3x3, x: 30.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 14, family: ir3x3, x: 32.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 15, family: ir3x3, x: 35.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 16, family: ir3x3, x: 37.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 17, family: ir3x3, x: 40.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 18, family: ir3x3, x: 42.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 19, family: ir3x3, x: 45.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 20, family: ir3x3, x: 47.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 21, family: ir3x3, x: 50.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 22, family: ir3x3, x: 52.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 23, family: ir3x3, x: 55.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 24, family: ir3x3, x: 57.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 25, family: ir3x3, x: 60.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 26, family: ir3x3, x: 62.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
