# regression/gait_torques: the torque-driven model (six joint torques, section 6.5), full cycle,
# 24 points, coarse solver, from the kinematics of the shipped reference solution.  Effort is the
# squared joint torque (N^2 m^2), hence its small weight (10 ran into the iteration limit).
# The reference gives this model its kinematics with zero torques, which is no solution of this
# problem, so the solve keeps IPOPT's own barrier start (mu_init 0.1, bound_push = bound_frac = 0.01)
# instead of the warm-start settings of a start at a solution: with those it took 329-489 iterations
# and ended Restoration_Failed (objective 24.0) under three of six emulated processors
# (tools/regression_spread.sh, 2026-12-23); with these, 152-305 iterations, every one at 1.0030056.
name: gait_torques
description: regression, torque-driven gait, 24 nodes
task: gait
options:
  model: {preset: gait2d_torques}
  solver: {preset: coarse, mu_init: 0.1, bound_push: 0.01, bound_frac: 0.01}
  problem:
    nodes: 24
    cycle: full
    speed_m_per_s: 1.325
    weights: {tracking: 1.0, effort: 0.001}
  start: {guess: reference, speeds: []}
subjects:
  explicit: [{height_m: 1.80, mass_kg: 75.0}]
factors:
  - name: model
    levels:
      - name: TORQUES
