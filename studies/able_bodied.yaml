# able_bodied: the default job of the README (`make run`).
# One subject (the reference body of the parameter table, 1.80 m and 75 kg, no muscle variation)
# walking at 1.325 m/s: 60 collocation points over a full gait cycle, backward Euler, tracking of
# Winter's normal data plus 10 x muscular effort (chapter III).  Solved from static standing through
# the speed continuation 0.5 -> 0.9 -> 1.325 m/s on a coarse mesh of 10 points, then on the 60 points
# (start.coarse_nodes: auto): 506 iterations, 4.8 s of solving on one core (7 s for the job with its
# NLP builds), objective 0.40174.  With coarse_nodes: off (the chain on 60 points throughout, which
# made gaitstudy/data/reference_gait.npz): 857 iterations, 27 s, objective 0.40635.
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
