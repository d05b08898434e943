# A straight walk: 10 steps of 0.2 m, the setting of the paper's Sec. VI
# (N = 75 samples of 20 ms, a 1.5 s preview, constant CoM height, predefined footsteps).
# Run: zmpc walk examples/straight.yaml --out out/straight
name: straight
robot:
  com_height: 0.8          # [m]
  mass: 40                 # [kg]
  foot: {length: 0.2, width: 0.1}
  safety_margin: 0.01      # [m] off every side of the foot for the ZMP constraints
footsteps:                 # generated: the last step brings the feet side by side
  steps: 10
  step_length: 0.2
  step_width: 0.2
  first_swing: left
timing:
  single_support: 0.7
  double_support: 0.1
  initial_double_support: 1.0
  final_double_support: 3.0
control_period: 0.02
preview:
  samples: 75
  period: 0.02
  sampling: uniform
weights: {zmp: 2000, velocity: 150, acceleration: 0.02, jerk: 1}
solver:
  name: as
  mode: exact
  hot_start: true
