name: explicit
robot: {com_height: 0.7, mass: 30, foot: {length: 0.16, width: 0.08}, safety_margin: 0.005}
footsteps:
  - {x: 0, y: 0.1, theta: 0, side: left}
  - {x: 0, y: -0.1, side: right}
  - {x: 0.15, y: 0.12, theta: 0.2, side: left}
  - {x: 0.25, y: -0.05, theta: 0.4, side: right}
  - {x: 0.3, y: 0.15, theta: 0.4, side: left}
timing: {single_support: 0.6, double_support: 0.2, initial_double_support: 0.4, final_double_support: 1.0}
control_period: 0.01
preview: {samples: 50, period: 0.03, sampling: aligned, first_sample: control}
height:
  interpolation: linear
  knots: [{t: 0, z: 0.7}, {t: 1.5, z: 0.65}, {t: 3, z: 0.7}]
weights: {zmp: 1000, velocity: 100, acceleration: 0, jerk: 0.5}
solver: {name: as, mode: approximate, max_iterations: 50, multiplier_tolerance: 1e-8, step_tolerance: 1e-12, regularization: 1e-3, hot_start: false}
disturbances:
  - {t: 1.2, velocity: [0.05, -0.1]}
  - {t: 2.0, impulse: [1, 2]}
fall: {margin: 0.1, stop_after: 0.3}
