# The APSCR motion controller's I/O board as the robot talks to it over Modbus (RTU on RS-485 or
# TCP): for every field of the robot's sensors (SensorFrame) and commands (ActuatorCommand), the
# table and address that hold it, and for numbers the encoding, value = raw * scale + offset in
# the unit given, the valid range and (inputs) the raw value with which the board reports that
# the sensor has failed. A value outside its range is as invalid as the fault value.
#
# The board's duties (behaviors/README.md, "What the hardware must do"): it drops every output to
# the safe state by itself when the watchdog register stops changing for timeout_ms, and applies
# outputs again only after the watchdog changes again with a command at rest (nothing open, nothing
# moving; drive power may be on). Outputs take effect only with a watchdog toggle.
#
# Tables: discrete_input (bits, FC 2), input_register (FC 4), coil (bits, FC 15), holding_register
# (FC 16). Types: int16, uint16, int32 (two registers, high word first). One tick reads each input
# table in one transaction and writes each output table in one: keep each table's addresses
# together.
format: apscr-register-map
version: 1
board: APSCR motion controller I/O board (Atmega128, firmware 1.x), register map v1

watchdog:
  holding_register: 0
  timeout_ms: 100

inputs:
  # Digital inputs.
  emergency_stop:            {discrete_input: 0}
  flame:                     {discrete_input: 1}
  backfire:                  {discrete_input: 2}
  roller_switch:             {discrete_input: 3}
  igniter_arm_out:           {discrete_input: 4}
  igniter_arm_home:          {discrete_input: 5}
  lpg_valve_open:            {discrete_input: 6}
  preheat_oxygen_valve_open: {discrete_input: 7}
  cutting_oxygen_valve_open: {discrete_input: 8}
  master_shutoff_open:       {discrete_input: 9}
  # ADC channels and serial devices, as the board's firmware scales them.
  ultrasonic_front_m:     {input_register: 0,  type: uint16, scale: 0.001,   unit: m,   range: [0, 6],       fault: 65535}
  ultrasonic_rear_m:      {input_register: 1,  type: uint16, scale: 0.001,   unit: m,   range: [0, 6],       fault: 65535}
  fence_front_m:          {input_register: 2,  type: uint16, scale: 0.0001,  unit: m,   range: [0, 1.5],     fault: 65535}
  fence_rear_m:           {input_register: 3,  type: uint16, scale: 0.0001,  unit: m,   range: [0, 1.5],     fault: 65535}
  strip_thickness_m:      {input_register: 4,  type: uint16, scale: 0.00001, unit: m,   range: [0, 0.5],     fault: 65535}
  inclinometer_roll_rad:  {input_register: 5,  type: int16,  scale: 0.0001,  unit: rad, range: [-1.5, 1.5],  fault: -32768}
  inclinometer_pitch_rad: {input_register: 6,  type: int16,  scale: 0.0001,  unit: rad, range: [-1.5, 1.5],  fault: -32768}
  oxygen_pressure_bar:    {input_register: 7,  type: int16,  scale: 0.001,   unit: bar, range: [-1, 20],     fault: -32768}
  lpg_pressure_bar:       {input_register: 8,  type: int16,  scale: 0.001,   unit: bar, range: [-1, 20],     fault: -32768}
  drive_position_m:       {input_register: 9,  type: int32,  scale: 0.0001,  unit: m,   range: [-1000, 1000], fault: -2147483648}
  drive_speed_mps:        {input_register: 11, type: int16,  scale: 0.0001,  unit: m/s, range: [-3, 3],      fault: -32768}
  boom_extension_m:       {input_register: 12, type: int16,  scale: 0.0002,  unit: m,   range: [-0.5, 6],    fault: -32768}
  derrick_height_m:       {input_register: 13, type: int16,  scale: 0.0001,  unit: m,   range: [-0.5, 1.5],  fault: -32768}
  torch_gap_m:            {input_register: 14, type: int16,  scale: 0.00005, unit: m,   range: [-0.3, 1.5],  fault: -32768}
  torch_tip_angle_rad:    {input_register: 15, type: int16,  scale: 0.0002,  unit: rad, range: [-0.5, 6.5],  fault: -32768}

outputs:
  # Digital outputs: relays, solenoids, the igniter's stepping motor, drive power.
  drive_enable:         {coil: 0}
  igniter_arm_out:      {coil: 1}
  spark:                {coil: 2}
  master_shutoff:       {coil: 3}
  lpg_valve:            {coil: 4}
  preheat_oxygen_valve: {coil: 5}
  cutting_oxygen_valve: {coil: 6}
  # Motion rates and setpoints (DAC, stepper and servo drives).
  drive_speed_mps:     {holding_register: 1, type: int16, scale: 0.00002, unit: m/s,   range: [-0.6, 0.6]}
  lateral_speed_mps:   {holding_register: 2, type: int16, scale: 0.00001, unit: m/s,   range: [-0.1, 0.1]}
  yaw_rate_radps:      {holding_register: 3, type: int16, scale: 0.00001, unit: rad/s, range: [-0.1, 0.1]}
  boom_speed_mps:      {holding_register: 4, type: int16, scale: 0.00001, unit: m/s,   range: [-0.3, 0.3]}
  derrick_speed_mps:   {holding_register: 5, type: int16, scale: 0.00001, unit: m/s,   range: [-0.3, 0.3]}
  torch_tip_angle_rad: {holding_register: 6, type: int16, scale: 0.0002,  unit: rad,   range: [-0.5, 6.5]}
  oxygen_setpoint_bar: {holding_register: 7, type: int16, scale: 0.001,   unit: bar,   range: [0, 20]}
  lpg_setpoint_bar:    {holding_register: 8, type: int16, scale: 0.001,   unit: bar,   range: [0, 20]}
