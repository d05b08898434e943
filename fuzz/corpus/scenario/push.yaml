name: push
robot:
  com_height: 0.8
  mass: 40
  foot: {length: 0.2, width: 0.1}
  safety_margin: 0.01
footsteps:
  steps: 10
  step_length: 0.2
  step_width: 0.2
timing:
  single_support: 0.7
  double_support: 0.1
  initial_double_support: 1.0
  final_double_support: 3.0
control_period: 0.02
preview:
  samples: 75
  period: 0.02
weights: {zmp: 2000, velocity: 150, acceleration: 0.02, jerk: 1}
solver: {name: as, mode: exact}
disturbances:
  - {t: 2.96, impulse: [0, 4]}
fall: {margin: 0.05}
