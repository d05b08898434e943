name: base
robot:
  com_height: 0.8
  mass: 40
  foot: {length: 0.2, width: 0.1}
  safety_margin: 0.01
footsteps:
  - {x: 0, y: 0.1, side: left}
  - {x: 0, y: -0.1, side: right}
  - {x: 1e5, y: 0.1, side: left}
  - {x: 1e5, y: -0.1, side: right}
timing:
  single_support: 0.7
  double_support: 0.1
  initial_double_support: 0.4
  final_double_support: 1.0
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
