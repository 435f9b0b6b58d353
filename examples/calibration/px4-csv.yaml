# Calibrate from a CSV exported from another tool (PX4 conventions: NED/FRD, microseconds, rad/s rotor
# speeds, normalised motor commands), read without conversion through the column map.
log:
  format: columns
  columns:
    t: timestamp
    position: [x, y, z]
    velocity: [vx, vy, vz]
    quaternion: [q0, q1, q2, q3]          # rotates FRD into NED
    rates: [gyro_x, gyro_y, gyro_z]
    acc: [accel_x, accel_y, accel_z]
    rpm: [esc0_rpm, esc1_rpm, esc2_rpm, esc3_rpm]
    command: [control0, control1, control2, control3]
    armed: armed
  units: {time: us, angles: rad, rotor_speed: rpm}
  frame: ned_frd
  command:
    kind: normalised                      # or pwm (us, e.g. actuator_outputs) with pwm_range below
    map: [1000, 6000, 0]                  # rpm = a0 + a1 u + a2 u^2, the starting values
    # pwm_range: [1000, 2000]             # kind pwm: PWM_MAIN_MIN, PWM_MAIN_MAX [us] of u = 0 and 1
  rotor_order: [1, 3, 4, 2]               # PX4 quad-x motor i is vehicle rotor rotor_order[i-1]
parameters:
  delay: {fit: true, upper: 0.1}
  command_a0: true
  command_a1: true
  rotor_drag: true                      # the H-force: fly some of the log at a few m/s
  hub_height: true
segments:
  time_range: [10, 300]
