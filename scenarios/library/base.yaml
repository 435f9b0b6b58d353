# The paper's set-up (Sections II-III), shared by the shipped scenarios: the paper's quadcopter 10 m
# above the pad, its gimbaled down-looking camera (Logitech C920 class), a laser rangefinder, a
# constant descent with heading hold, and the pilot at 20 Hz. Keys: docs/scenario-format.md.
name: base
seed: 1
uavs:
  - vehicle: paper-quad
    position: [0, 0, 10]          # [m] from the pad centre at t = 0
    velocity: [0, 0, 0]           # [m/s] relative to the carrier
    drag: [0.1, 0.1, 0.15]        # [N/(m/s)] so that wind acts on the paper's drag-free quad
carrier:
  type: pad
  # A nested layout (docs/scenario-format.md): the large marker reads from 26 m down to ~1 m, the small
  # one on its central cells from 2.6 m down to touchdown; the pad's pose comes from every whole one.
  pad:
    size: 1.0
    dictionary: DICT_4X4_50
    markers: [{id: 10, size: 0.8}, {id: 20, size: 0.08}]
camera:
  resolution: [640, 480]
  fov_deg: 78
  distortion: [0, 0, 0, 0, 0]
  rate: 30
  latency: 0.05
  pixel_noise: 0.5
  dropout: 0.0
sensors:
  rangefinder: {min_range: 0.05, max_range: 40, noise: 0.02}
  velocity_noise: 0.02
  rate_noise: 0.005
task:
  time_limit: 40
  descent_rate: 0.5
  pilot_rate: 20
  max_tilt_deg: 20
  end_on_target_lost: true
  observation: paper
  success: {radius: 0.5, max_vertical_speed: 1.0, max_horizontal_speed: 1.0, max_tilt_deg: 15}
