# pareto_tta: the Pareto front of chapter III (figures 9-10). A reference subject with a right
# transtibial prosthesis minimises tracking + 10 effort + w * asymmetry (eq 3.1-3.3) for a sweep of
# the asymmetry weight w, each weight warm-started from the previous one and the first (w = 0, TTA1)
# from the able-bodied gait. Our asymmetry term is eq 3.3 in N^2 m^2 s, so the useful weights are
# smaller than the dissertation's; the sweep spans the knee of the front. `gaitstudy report` draws
# each term against w and marks dominated points.
name: pareto_tta
description: chapter III Pareto front of effort/tracking against joint-moment asymmetry (TTA)
task: gait
options:
  model: {preset: gait2d}
  # tol 1e-4: the IPOPT tolerance the figures above were measured at (the default until 2026-12-16).
  # The default is now 1e-8, which reaches lower optima (ocp.problem.SolverSettings.tol); this study
  # has not been run at it yet.
  solver: {preset: default, tol: 1.0e-4}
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
