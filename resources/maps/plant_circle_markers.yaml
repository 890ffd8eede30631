# Circle markers (circle4x4) on the white ceiling of a bay without the IR landmarks: one
# every 2.5 m above the robot's lane, 6.0 m above the floor, squares of 0.30 m.
landmarks:
  - {id: 101, family: circle4x4, x: 0.0, y: -0.55, z: 6.0, yaw_deg: 0.0, side: 0.30}
  - {id: 138, family: circle4x4, x: 2.5, y: -0.55, z: 6.0, yaw_deg: 90.0, side: 0.30}
  - {id: 175, family: circle4x4, x: 5.0, y: -0.55, z: 6.0, yaw_deg: 0.0, side: 0.30}
  - {id: 212, family: circle4x4, x: 7.5, y: -0.55, z: 6.0, yaw_deg: 90.0, side: 0.30}
  - {id: 249, family: circle4x4, x: 10.0, y: -0.55, z: 6.0, yaw_deg: 0.0, side: 0.30}
  - {id: 286, family: circle4x4, x: 12.5, y: -0.55, z: 6.0, yaw_deg: 90.0, side: 0.30}
  - {id: 323, family: circle4x4, x: 15.0, y: -0.55, z: 6.0, yaw_deg: 0.0, side: 0.30}
  - {id: 360, family: circle4x4, x: 17.5, y: -0.55, z: 6.0, yaw_deg: 90.0, side: 0.30}
  - {id: 397, family: circle4x4, x: 20.0, y: -0.55, z: 6.0, yaw_deg: 0.0, side: 0.30}
  - {id: 434, family: circle4x4, x: 22.5, y: -0.55, z: 6.0, yaw_deg: 90.0, side: 0.30}
  - {id: 471, family: circle4x4, x: 25.0, y: -0.55, z: 6.0, yaw_deg: 0.0, side: 0.30}
  - {id: 508, family: circle4x4, x: 27.5, y: -0.55, z: 6.0, yaw_deg: 90.0, side: 0.30}
  - {id: 545, family: circle4x4, x: 30.0, y: -0.55, z: 6.0, yaw_deg: 0.0, side: 0.30}
  - {id: 582, family: circle4x4, x: 32.5, y: -0.55, z: 6.0, yaw_deg: 90.0, side: 0.30}
  - {id: 619, family: circle4x4, x: 35.0, y: -0.55, z: 6.0, yaw_deg: 0.0, side: 0.30}
  - {id: 656, family: circle4x4, x: 37.5, y: -0.55, z: 6.0, yaw_deg: 90.0, side: 0.30}
  - {id: 693, family: circle4x4, x: 40.0, y: -0.55, z: 6.0, yaw_deg: 0.0, side: 0.30}
  - {id: 730, family: circle4x4, x: 42.5, y: -0.55, z: 6.0, yaw_deg: 90.0, side: 0.30}
  - {id: 767, family: circle4x4, x: 45.0, y: -0.55, z: 6.0, yaw_deg: 0.0, side: 0.30}
  - {id: 804, family: circle4x4, x: 47.5, y: -0.55, z: 6.0, yaw_deg: 90.0, side: 0.30}
  - {id: 841, family: circle4x4, x: 50.0, y: -0.55, z: 6.0, yaw_deg: 0.0, side: 0.30}
  - {id: 878, family: circle4x4, x: 52.5, y: -0.55, z: 6.0, yaw_deg: 90.0, side: 0.30}
  - {id: 915, family: circle4x4, x: 55.0, y: -0.55, z: 6.0, yaw_deg: 0.0, side: 0.30}
  - {id: 952, family: circle4x4, x: 57.5, y: -0.55, z: 6.0, yaw_deg: 90.0, side: 0.30}
  - {id: 989, family: circle4x4, x: 60.0, y: -0.55, z: 6.0, yaw_deg: 0.0, side: 0.30}
  - {id: 1026, family: circle4x4, x: 62.5, y: -0.55, z: 6.0, yaw_deg: 90.0, side: 0.30}
