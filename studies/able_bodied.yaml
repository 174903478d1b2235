# able_bodied: the default job of the README (`make run`).
# One subject (the reference body of the parameter table, 1.80 m and 75 kg, no muscle variation)
# walking at 1.325 m/s: 60 collocation points over a full gait cycle, backward Euler, tracking of
# Winter's normal data plus 10 x muscular effort (chapter III).  Solved from static standing through
# the speed continuation 0.5 -> 0.9 -> 1.325 m/s on a coarse mesh of 10 points, then on the 60 points
# (start.coarse_nodes: auto): 551 iterations, 6.0-6.5 s of solving on one core (7.3 s for the job with
# its NLP builds, 8.2 s for `gaitstudy run`), objective 0.395727, every tracked signal within 1 SD of
# Winter's mean on at least 53 of the 60 points (right hip flexion; the others 54-60).  With
# coarse_nodes: off (the chain on 60 points throughout): 1229 iterations, 38-40 s, objective 0.396072.
# Measured at the default IPOPT tol 1e-8 (2026-12-16); at the earlier 1e-4 IPOPT stopped early:
# 506 iterations, 4.8 s, 0.40174, and off 857 iterations, 27 s, 0.40635 (which made
# gaitstudy/data/reference_gait.npz).
name: able_bodied
description: reference subject, able-bodied gait at 1.325 m/s (chapter III)
task: gait
options:
  model: {preset: gait2d}
  solver: {preset: default}
  problem:
    nodes: 60
    scheme: backward_euler
    cycle: full
    speed_m_per_s: 1.325
    weights: {tracking: 1.0, effort: 10.0}
  start: {guess: standing, speeds: [0.5, 0.9]}
subjects:
  explicit: [{height_m: 1.80, mass_kg: 75.0}]
factors:
  - name: model
    levels:
      - name: ABLE
