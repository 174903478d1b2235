# able_bodied: the default job of the README (`make run`).
# One subject (the reference body of the parameter table, 1.80 m and 75 kg, no muscle variation)
# walking at 1.325 m/s: 60 collocation points over a full gait cycle, backward Euler, tracking of
# Winter's normal data plus 10 x muscular effort (chapter III).  Solved from static standing through
# the speed continuation 0.5 -> 0.9 -> 1.325 m/s on a coarse mesh of 10 points, then on the 60 points
# (start.coarse_nodes: auto): 677 iterations, 13.4 s for the job on one core (14.1 s for `gaitstudy
# run`; the solves alone 9.2-9.4 s in `gaitstudy bench gait`), objective 0.396072, every tracked signal
# within 1 SD of Winter's mean on at least 54 of the 60 points (2026-12-16, evening).  Which coarse
# solution a cold start finds changes with rounding-level changes of the code and of the machine: the
# same solver code took 941 iterations, 17.8 s, 0.400254 on the machine of the session before (its
# coarse chain ended in a poor coarse solution, objective 13.8-17.2 at 10 points against 2.3-3.0 here),
# and 551 iterations, 7.3 s, 0.395727 there before the tracking spline of 2026-12-16.  Subjects of
# 1.76-1.84 m took 4.8-8.7 s (ocp.continuation).  With coarse_nodes: off (the chain on 60 points
# throughout): 1019 iterations, 30 s, objective 0.400254.  At the IPOPT tol 1e-4 of before 2026-12-16 IPOPT stopped
# early: 506 iterations, 4.8 s, 0.40174, and off 857 iterations, 27 s, 0.40635 (which made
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
