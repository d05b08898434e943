name: base
robot:
  com_height: 0.8
  mass: 40
  foot: {length: 0.2, width: 0.1}
  safety_margin: 0.01
footsteps:
  steps: 30
  step_length: 0.2
  step_width: 0.2
  first_swing: left
timing:
  single_support: 0.7
  double_support: 0.1
  initial_double_support: 0.4
  final_double_support: 30.0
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
adaptation: {weight: 1e-6, carry: true, shift: {x: [-10, 10], y: [-10, 10]}}
disturbances:
  - {t: 1.00, velocity: [100, 100]}
  - {t: 1.02, velocity: [100, 100]}
  - {t: 1.04, velocity: [100, 100]}
  - {t: 1.06, velocity: [100, 100]}
  - {t: 1.08, velocity: [100, 100]}
  - {t: 1.10, velocity: [100, 100]}
  - {t: 1.12, velocity: [100, 100]}
  - {t: 1.14, velocity: [100, 100]}
  - {t: 1.16, velocity: [100, 100]}
  - {t: 1.18, velocity: [100, 100]}
  - {t: 1.20, velocity: [100, 100]}
  - {t: 1.22, velocity: [100, 100]}
  - {t: 1.24, velocity: [100, 100]}
  - {t: 1.26, velocity: [100, 100]}
  - {t: 1.28, velocity: [100, 100]}
  - {t: 1.30, velocity: [100, 100]}
  - {t: 1.32, velocity: [100, 100]}
  - {t: 1.34, velocity: [100, 100]}
  - {t: 1.36, velocity: [100, 100]}
  - {t: 1.38, velocity: [100, 100]}
  - {t: 1.40, velocity: [100, 100]}
  - {t: 1.42, velocity: [100, 100]}
  - {t: 1.44, velocity: [100, 100]}
  - {t: 1.46, velocity: [100, 100]}
  - {t: 1.48, velocity: [100, 100]}
  - {t: 1.50, velocity: [100, 100]}
  - {t: 1.52, velocity: [100, 100]}
  - {t: 1.54, velocity: [100, 100]}
  - {t: 1.56, velocity: [100, 100]}
  - {t: 1.58, velocity: [100, 100]}
  - {t: 1.60, velocity: [100, 100]}
  - {t: 1.62, velocity: [100, 100]}
  - {t: 1.64, velocity: [100, 100]}
  - {t: 1.66, velocity: [100, 100]}
  - {t: 1.68, velocity: [100, 100]}
  - {t: 1.70, velocity: [100, 100]}
  - {t: 1.72, velocity: [100, 100]}
  - {t: 1.74, velocity: [100, 100]}
  - {t: 1.76, velocity: [100, 100]}
  - {t: 1.78, velocity: [100, 100]}
  - {t: 1.80, velocity: [100, 100]}
  - {t: 1.82, velocity: [100, 100]}
  - {t: 1.84, velocity: [100, 100]}
  - {t: 1.86, velocity: [100, 100]}
  - {t: 1.88, velocity: [100, 100]}
  - {t: 1.90, velocity: [100, 100]}
  - {t: 1.92, velocity: [100, 100]}
  - {t: 1.94, velocity: [100, 100]}
  - {t: 1.96, velocity: [100, 100]}
  - {t: 1.98, velocity: [100, 100]}
  - {t: 2.00, velocity: [100, 100]}
  - {t: 2.02, velocity: [100, 100]}
  - {t: 2.04, velocity: [100, 100]}
  - {t: 2.06, velocity: [100, 100]}
  - {t: 2.08, velocity: [100, 100]}
  - {t: 2.10, velocity: [100, 100]}
  - {t: 2.12, velocity: [100, 100]}
  - {t: 2.14, velocity: [100, 100]}
  - {t: 2.16, velocity: [100, 100]}
  - {t: 2.18, velocity: [100, 100]}
  - {t: 2.20, velocity: [100, 100]}
  - {t: 2.22, velocity: [100, 100]}
  - {t: 2.24, velocity: [100, 100]}
  - {t: 2.26, velocity: [100, 100]}
  - {t: 2.28, velocity: [100, 100]}
  - {t: 2.30, velocity: [100, 100]}
  - {t: 2.32, velocity: [100, 100]}
  - {t: 2.34, velocity: [100, 100]}
  - {t: 2.36, velocity: [100, 100]}
  - {t: 2.38, velocity: [100, 100]}
  - {t: 2.40, velocity: [100, 100]}
  - {t: 2.42, velocity: [100, 100]}
  - {t: 2.44, velocity: [100, 100]}
  - {t: 2.46, velocity: [100, 100]}
  - {t: 2.48, velocity: [100, 100]}
  - {t: 2.50, velocity: [100, 100]}
  - {t: 2.52, velocity: [100, 100]}
  - {t: 2.54, velocity: [100, 100]}
  - {t: 2.56, velocity: [100, 100]}
  - {t: 2.58, velocity: [100, 100]}
  - {t: 2.60, velocity: [100, 100]}
  - {t: 2.62, velocity: [100, 100]}
  - {t: 2.64, velocity: [100, 100]}
  - {t: 2.66, velocity: [100, 100]}
  - {t: 2.68, velocity: [100, 100]}
  - {t: 2.70, velocity: [100, 100]}
  - {t: 2.72, velocity: [100, 100]}
  - {t: 2.74, velocity: [100, 100]}
  - {t: 2.76, velocity: [100, 100]}
  - {t: 2.78, velocity: [100, 100]}
  - {t: 2.80, velocity: [100, 100]}
  - {t: 2.82, velocity: [100, 100]}
  - {t: 2.84, velocity: [100, 100]}
  - {t: 2.86, velocity: [100, 100]}
  - {t: 2.88, velocity: [100, 100]}
  - {t: 2.90, velocity: [100, 100]}
  - {t: 2.92, velocity: [100, 100]}
  - {t: 2.94, velocity: [100, 100]}
  - {t: 2.96, velocity: [100, 100]}
  - {t: 2.98, velocity: [100, 100]}
fall: {margin: 100, stop_after: 604800}
