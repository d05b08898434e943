# Nonuniform sampling (paper Sec. IV-A): a 10 ms control loop with only N = 20 samples over
# a preview of about 1.6 s. The samples are cut at most 100 ms long *per support phase*, so
# that every single/double support switch is a sample boundary ("aligned"): a 0.75 s single
# support becomes 8 samples of 90-100 ms, a 0.15 s double support 2 samples of 70-80 ms, the
# 3 s final one 30 samples of 100 ms. The first sample runs from now to the next boundary.
# A uniform 10 ms grid over the same horizon would need 160 samples.
name: nonuniform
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
  single_support: 0.75
  double_support: 0.15
  initial_double_support: 1.0
  final_double_support: 3.0
control_period: 0.01
preview:
  samples: 20
  period: 0.1
  sampling: aligned
  first_sample: regular
weights: {zmp: 2000, velocity: 150, acceleration: 0.02, jerk: 1}
solver: {name: as, mode: exact}
