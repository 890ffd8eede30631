# An example for a real robot, to copy to /etc/apscr/robot.yaml and adapt:
#   apscr-onboard --config /etc/apscr/robot.yaml
#   apscr-onboard --config /etc/apscr/robot.yaml --print-config   # what it will run with
# Every key stands for one option of apscr-onboard (its --help says more); an option on the
# command line overrides the key. null, or a key left out, is the program's default. Relative
# paths are from this file's folder and nowhere else: a file that is not there is refused,
# naming this file's line. Copied to /etc/apscr/, give the register map, the camera file and
# the landmark map as absolute paths (or copy them beside it): the installed ones are under
# PREFIX/share/apscr/resources/. --hardware or --sim on the command line drops
# board_is_simulated and insecure from this file.
version: 1
hardware:
  # The motion controller's I/O board over Modbus: an RS-485 line at 460800 baud, unit 1
  # (115200 baud does not carry the default map in a 10 ms tick: the program refuses it and
  # names both times), or modbus-tcp:HOST:PORT for an Ethernet I/O module on the robot's own
  # segment.
  endpoint: modbus-rtu:/dev/ttyS1,460800,8N1,unit=1
  register_map: ../hardware/io_board_v1.yaml   # versioned; its watchdog is 100 ms
  control_tick_ms: 10          # at most half the board's watchdog
  max_stall_ms: null           # null: the watchdog less two ticks (80 ms)
  board_is_simulated: false    # true only for apscr-io-sim
link:
  domain: 0
  partition: bay1              # one partition per robot on a shared network
  dds_config: null             # the plant network's Cyclone configuration (null: loopback)
  security_dir: /etc/apscr/pki/robot   # this host's bundle: scripts/make_pki.sh DIR robot:robot
  security_identity: robot
  insecure: false              # never true on a plant
logging:
  level: info                  # debug, info, warning or error; to the journal under systemd
procedure:
  travel_speed_mps: 0.25       # between cuts, along the fence
  start_x_m: 0.5
  strip: 1.5x60x0.1            # the expected poor strip; the robot measures its thickness
  crane_capacity_t: 20         # the heaviest piece the crane lifts
  time_scale: 1                # always 1 on a real board
  insertion_table: ../cutting/insertion_table.csv   # the insertion table (Table 1's pressures and flow)
  speed_table: ../cutting/speed_table.csv
  steer_gain_per_s: 1.0        # steering toward the fence line
  preheat_confirm_timeout_s: 300   # how long the robot waits for Moving Forward after preheat
  confirm_each_move: false     # true: the operator releases each move to the next cut
safety:
  max_sensor_age_ms: 50        # an older reading stops the robot
  max_future_stamp_ms: 5       # a reading stamped in the future stops the robot
  station_timeout_ms: 350      # no station heartbeat this long: the link is lost
  ignition_attempts: 3         # per cut; then a lockout only an abort clears
  purge_s: 10                  # gas shut after a failed ignition
localization:
  camera: ../cameras/ir_upward.yml     # the upward IR camera's calibration (apscr calibrate)
  landmarks: ../maps/plant_landmarks.yaml   # the surveyed ceiling landmarks
  camera_z_m: 1.2              # optical centre above the robot origin
  camera_every: 5              # localize a ceiling frame every 5 ticks
  forward_camera_every: 5      # forward RGB-D visual odometry every 5 ticks
  ceiling_camera: aravis:Basler-acA1300-12345678   # the IR ceiling camera (GenICam, Aravis)
  ceiling_fps: 10
  wheel_noise_along_per_m: 0.05    # the filter's model of the wheels' odometry
  wheel_noise_across_per_m: 0.02
  wheel_noise_yaw_per_m: 0.01
recording:
  # Full-resolution frames on the robot's own disk, for localizing a run again
  # (apscr localize / apscr odometry RECORDING.mcap). The folder must exist.
  # frames_dir: /var/lib/apscr/frames
  ceiling_every_s: 1           # a ceiling frame a second, and those around every rejected fix
  forward_every_s: 0           # forward RGB-D frames: none (0.1: every one)
  frames_max_mb: 4000          # recording stops at this size
