# Calibrate from an alight flight log (alight simulate, or a CSV in docs/flight-log.md's layout).
# Every key is optional; these are the defaults, written out. docs/calibration.md explains each.
log:
  format: alight
parameters:
  k_thrust: {fit: true, lower: 0}
  k_moment: {fit: true, lower: 0}
  mass: false                  # held: specific force fixes only k_thrust / mass
  inertia_x: {fit: true, lower: 0}
  inertia_y: {fit: true, lower: 0}
  inertia_z: {fit: true, lower: 0}
  drag_x: false
  drag_y: false
  drag_z: false
  rotor_drag: {fit: false, lower: 0}   # the H-force; fit it (and hub_height) on logs with a few m/s
  hub_height: false
  motor_gain: {fit: true, lower: 0}
  motor_gain_down: false       # true: a separate gain for spinning down
  delay: {fit: false, lower: 0, upper: 0.5}
weights:                       # stated standard deviations of the residuals
  specific_force: 0.05         # [m/s^2]
  angular_acceleration: 0.5    # [rad/s^2]
  rpm: 10                      # [rpm]
loss: {type: huber, scale: 3}  # in units of the weights
segments:
  min_thrust_to_weight: 0.3    # below: landed, left out
  saturation_margin: 0.01      # commands this close to an end of the range: saturated, left out
derivative_half_span: 0.01     # [s]
motor_window: 0.1              # [s]
solver: {max_iterations: 100, threads: 1}
identifiability: {max_relative_std: 0.1}
uncertainty: {window: 1, compare_halves: true, model_error_sigmas: 3}   # robust covariance, slow/fast halves
report: {plots: true}
