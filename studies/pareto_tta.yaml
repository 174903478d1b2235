# pareto_tta: the Pareto front of chapter III (figures 9-10). A reference subject with a right
# transtibial prosthesis minimises tracking + 10 effort + w * asymmetry (eq 3.1-3.3) for a sweep of
# the asymmetry weight w, each weight warm-started from the previous one and the first (w = 0, TTA1)
# from the able-bodied gait. Our asymmetry term is eq 3.3 in N^2 m^2 s, so the useful weights are
# smaller than the dissertation's; the sweep spans the knee of the front. `gaitstudy report` draws
# each term against w and marks dominated points.
# Run whole at the default IPOPT tol 1e-8 (2026-12-17, `gaitstudy run studies/pareto_tta.yaml`, one
# core, the other busy: 3 min 25 s; ABLE 188 s of it, the six TTA steps 313 iterations, 15.7 s, each
# started warm from its guess job, ocp.continuation.warm_settings): against w = 0 (TTA1, objective
# 0.732241), J1 = tracking + 10 effort rises by 0.7, 2.2, 5.9, 11.6 and 19.0 % while the asymmetry
# falls by 46, 68, 86, 95 and 98.6 % for w = 1e-4 ... 1e-2 (2026-12-16, with IPOPT's default start
# settings for the TTA steps: 5.5 min, the same percentages to within 0.1 points; at tol 1e-4 to within
# 0.4 points, objectives 0.4-0.8 % higher).  Chapter III: asymmetry -70 % for +11 % in J1 (TTA2) and
# +33 % for TTA3 (its weights are in other units).
# Run whole again with MUMPS's scaling 8 (2026-12-17, the default since; SolverSettings.mumps_scaling),
# one core with the other busy: 1 min 52 s wall; ABLE 1462 iterations, 90 s (before 188 s), the six
# TTA steps 321 iterations, 20.6 s; the same front to within 0.1 points (J1 +0.7, 2.2, 5.9, 11.6 and
# 19.0 %, asymmetry -45.6, -68.1, -86.1, -94.8 and -98.6 %; TTA1 0.732241).
name: pareto_tta
description: chapter III Pareto front of effort/tracking against joint-moment asymmetry (TTA)
task: gait
options:
  model: {preset: gait2d}
  solver: {preset: default}
  problem:
    nodes: 60
    cycle: full
    speed_m_per_s: 1.325
    weights: {tracking: 1.0, effort: 10.0, asymmetry: 0.0}
  # coarse_nodes off: the figures above come from the chain on the problem's points; the coarse
  # first stage of a cold start (start.coarse_nodes: auto, the default) was not run on this study.
  start: {guess: standing, speeds: [0.5, 0.9], coarse_nodes: off}
subjects:
  explicit: [{height_m: 1.80, mass_kg: 75.0}]
factors:
  - name: model
    levels:
      - name: ABLE
      - name: TTA
        options: {model: {prosthesis: {side: right}}}
        guess: ABLE
  - name: weight_asymmetry
    within: {model: [TTA]}
    path: problem.weights.asymmetry
    values: [0.0, 0.0001, 0.0003, 0.001, 0.003, 0.01]
    chain: true
reference: ABLE
# With IPOPT's default start settings (before 2026-12-17) the w = 0.0003 step cycled without
# second-order corrections (max_soc 0: the constraint violation fell from 7e-2 to 2e-3 and jumped back
# every 100 iterations at mu 2e-6) and ended at 3000 iterations; with max_soc 4 it solved in 118
# iterations (0.775499).  Started warm it solves in 31 iterations (0.775498); the retry stays for a
# step that cycles.  max_soc 0 stays
# the default: on the default paths 4 is slower (the chain from standing 15 -> 32 s, TTA1 warm 1.7 ->
# 2.2 s, from the reference 1.2 -> 2.0 s).
retry: [{solver: {max_soc: 4}}]
