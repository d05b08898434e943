# A 5 ms control loop with 20 ms preview samples: N = 75 samples cover about 1.5 s. The
# samples sit on a fixed 20 ms grid (every phase here lasts a multiple of 20 ms, so the
# phase-aligned grid is uniform): the first sample runs from now to the next grid point, so
# it lasts 20, 15, 10 or 5 ms, and the first jerk is applied for exactly one control period
# (5 ms) by exact integration. The hot start shifts the previous active set by 1 when a
# grid point has passed and by 0 otherwise (docs/walking.md, Sec. 6.2). Between grid points
# the ZMP is not a QP sample: the closed loop reports how far it strays (Sec. 5.3).
name: fast control
robot:
  com_height: 0.8
  mass: 40
  foot: {length: 0.2, width: 0.1}
  safety_margin: 0.01
footsteps:
  steps: 8
  step_length: 0.2
  step_width: 0.2
timing:
  single_support: 0.7
  double_support: 0.1
  initial_double_support: 1.0
  final_double_support: 3.0
control_period: 0.005
preview:
  samples: 75
  period: 0.02
  sampling: aligned
  first_sample: regular
weights: {zmp: 2000, velocity: 150, acceleration: 0.02, jerk: 1}
solver: {name: as, mode: exact}
