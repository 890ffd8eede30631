# Ceiling landmarks of the default cutting bay (ir3x3), above the robot's lane along the
# guide fence: one every 2.5 m from x = 0 to 62.5 m, 6.0 m above the floor, pitch 0.10 m.
# Any two IDs differ in at least 3 bits, so a landmark misread in 1 or 2 bits never reads as
# another one (`apscr map check`). They replace the numbering 1..26 of before 2026-12-22 and
# reuse none of it: a plate still carrying an old number is not in this map (no fix from it),
# never taken for another place. Relabel the plates with the map. The yaw alternates so that
# neighbours are told apart by eye too.
landmarks:
  - {id: 27, family: ir3x3, x: 0.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 28, family: ir3x3, x: 2.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 32, family: ir3x3, x: 5.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 39, family: ir3x3, x: 7.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 65, family: ir3x3, x: 10.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 70, family: ir3x3, x: 12.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 106, family: ir3x3, x: 15.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 109, family: ir3x3, x: 17.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 115, family: ir3x3, x: 20.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 116, family: ir3x3, x: 22.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 130, family: ir3x3, x: 25.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 133, family: ir3x3, x: 27.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 169, family: ir3x3, x: 30.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 174, family: ir3x3, x: 32.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 200, family: ir3x3, x: 35.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 207, family: ir3x3, x: 37.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 259, family: ir3x3, x: 40.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 260, family: ir3x3, x: 42.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 305, family: ir3x3, x: 45.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 310, family: ir3x3, x: 47.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 336, family: ir3x3, x: 50.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 343, family: ir3x3, x: 52.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 408, family: ir3x3, x: 55.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 415, family: ir3x3, x: 57.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
  - {id: 480, family: ir3x3, x: 60.0, y: -0.55, z: 6.0, yaw_deg: 0.0, pitch: 0.10}
  - {id: 487, family: ir3x3, x: 62.5, y: -0.55, z: 6.0, yaw_deg: 90.0, pitch: 0.10}
