# Ceiling landmarks of the default cutting bay (ir3x3), above the robot's lane along the
# guide fence: one every 2.5 m from x = 0 to 62.5 m, 6.0 m above the floor, pitch 0.10 m.
# IDs from `apscr map suggest-ids 26 --family ir3x3`: any two differ in at least 3 bits, so
# a landmark misread in 1 or 2 bits never reads as another one (`apscr map check`). The yaw
# alternates so that neighbours are told apart by eye too.
landmarks:
  - {id: 1, family: ir3x3, x: 0.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 6, family: ir3x3, x: 2.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 24, family: ir3x3, x: 5.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 31, family: ir3x3, x: 7.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 42, family: ir3x3, x: 10.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 45, family: ir3x3, x: 12.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 51, family: ir3x3, x: 15.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 52, family: ir3x3, x: 17.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 75, family: ir3x3, x: 20.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 76, family: ir3x3, x: 22.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 82, family: ir3x3, x: 25.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 85, family: ir3x3, x: 27.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 96, family: ir3x3, x: 30.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 103, family: ir3x3, x: 32.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 121, family: ir3x3, x: 35.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 126, family: ir3x3, x: 37.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 384, family: ir3x3, x: 40.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 391, family: ir3x3, x: 42.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 409, family: ir3x3, x: 45.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 414, family: ir3x3, x: 47.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 427, family: ir3x3, x: 50.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 428, family: ir3x3, x: 52.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 434, family: ir3x3, x: 55.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 437, family: ir3x3, x: 57.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 458, family: ir3x3, x: 60.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 461, family: ir3x3, x: 62.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
