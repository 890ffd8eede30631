# The simulated robot: apscr-onboard --config resources/robot/sim.yaml
# (the same as apscr-onboard --sim with its defaults). Every key stands for one option of
# apscr-onboard (its --help says more); an option on the command line overrides the key.
# null, or a key left out, is the program's default. Relative paths are from this folder (a
# file that is not there is refused, naming the line).
version: 1
sim: true
link:
  domain: 0
  partition: apscr
procedure:
  travel_speed_mps: 0.25
  start_x_m: 0.5
  strip: 1.5x60x0.1
  crane_capacity_t: 20
  time_scale: 1
localization:
  camera: ../cameras/ir_upward.yml
  landmarks: ../maps/plant_landmarks.yaml
  camera_z_m: 1.2
  camera_every: 5
  forward_camera_every: 5
simulator:
  ceiling: ir
  lens: null     # the simulated lens: null is the same file as localization.camera
  faults: []     # KIND@CUT:PHASE, e.g. flame-loss@2:Preheating4Cutting
