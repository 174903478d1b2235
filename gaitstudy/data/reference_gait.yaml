# reference_gait: the job whose solution is gaitstudy/data/reference_gait.npz, the `reference` initial
# guess (gaitstudy/data/README.md).  The reference body (1.80 m, 75 kg, no muscle variation) walking at
# 1.325 m/s: 60 collocation points over a full gait cycle, backward Euler, tracking of Winter's normal
# data plus 10 x muscular effort, the default solver (IPOPT tol 1e-8), solved from Winter's data on the
# 10-point coarse mesh first, then on the 60 points (start.coarse_nodes: auto).  Of the default paths this
# start reaches the lowest optimum (``gaitstudy bench gait``): 2026-12-17, one core, 318 iterations,
# 5.5-6.4 s for the job, objective 0.395181, against 0.396072 for the chain from standing of
# studies/able_bodied.yaml.  MUMPS's scaling stays at IPOPT's automatic 77, the default when the file
# was made: so the job writes this file bit for bit (with the default 8 since, the same optimum in 301
# iterations, states within 1e-5).
name: reference_gait
description: the shipped reference solution (reference subject, able-bodied, 1.325 m/s, from Winter's data)
task: gait
options:
  model: {preset: gait2d}
  solver: {preset: default, mumps_scaling: 77}
  problem:
    nodes: 60
    scheme: backward_euler
    cycle: full
    speed_m_per_s: 1.325
    weights: {tracking: 1.0, effort: 10.0}
  start: {guess: winter, speeds: []}
subjects:
  explicit: [{height_m: 1.80, mass_kg: 75.0}]
factors:
  - name: model
    levels:
      - name: ABLE
