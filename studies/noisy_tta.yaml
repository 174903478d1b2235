# noisy_tta: section 6.6 (chapter VI). The muscle-driven model, able-bodied and with the right-side
# transtibial prosthesis (ankle spring 600 N m/rad, damper 15 N m s/rad, three muscles removed),
# walks 5 consecutive full cycles (60 points each, backward Euler; the text: 10, see below) under uniform noise on the hip
# and knee moments; the excitations follow eq 6.29 with one position and one velocity gain for all
# muscles (feedback of each muscle's stretch, gaitstudy/ocp/multicycle.py); objective eq 6.33
# (W_effort 10, chapter III's) with regularisation W_reg = 1e-4: the text's W_reg = 1 makes J_reg
# eight times the effort term in this implementation (measured on the deterministic gait: 13.1
# against 1.65), against eq 2.17's rule that J_reg be much smaller than the other terms; at 1e-4 it
# is 7 % of the effort term.  The deterministic able-bodied gait
# warm-starts the deterministic TTA gait; each warm-starts its noise continuation 0.1, 1, 10 N m.
# Outcome: the co-contraction index of eq 6.34 (vasti, hamstrings, first 40 % of each side's
# cycle) per side, mean and SD over the cycles.
# 10 cycles (30 972 variables, 39 600 constraints) measured here: build 273 s, 3.0 GB, the first
# series solve 127 iterations in 1273 s (10 s per iteration, the other core busy), so the eight jobs
# would take hours; 5 cycles keep the study within a session.
# Measured (2026-12-15, 2 cores shared with other runs): 8 of 8 solved in 46 min.  Co-contraction on
# the prosthesis (right) side: TTA 28.8-29.7 % against ABLE 51.5-53.2 % at every amplitude (the
# text: 63-69 % against 33 %, not reproduced); the prosthesis-side hamstrings are more active in
# mid-stance, the vasti nearly silent there.  Gains of order 1e-2 (TTA), as the text reports.
name: noisy_tta
description: section 6.6, muscle-driven ABLE and TTA gait over 5 cycles under hip and knee moment noise
task: noisy_gait
options:
  model: {preset: gait2d}
  problem:
    nodes: 60
    cycle: full
    scheme: backward_euler
    speed_m_per_s: 1.325
    weights: {effort: 10.0, regularisation: 1.0e-4}
  start: {guess: standing}
  # tol 1e-4: the IPOPT tolerance the figures above were measured at (the default until 2026-12-16).
  # The default is now 1e-8, which reaches lower optima (ocp.problem.SolverSettings.tol), but this
  # study's first job does not finish at it.  Measured on ABLE at amplitude 0 (2026-12-17, one core,
  # the other busy): the deterministic chain from standing took 945, 442 and 605 iterations (117 s).
  # The 5-cycle series from it then took 1000 iterations in 2695 s without converging (objective
  # 0.1708), with the warm-start settings noisy_gait_cycles gives its 20 cycles (mu_init 1e-4,
  # bound_push = bound_frac = 1e-8).  With IPOPT's defaults it ran 228 iterations in 7 min without
  # converging (2026-12-16).
  solver: {max_iter: 1000, tol: 1.0e-4}
  noise: {cycles: 5, distribution: uniform, feedback: shared, seed: 0, joints: [hip_r, knee_r, hip_l, knee_l],
          max_gain_p: 10.0, max_gain_d: 1.0}
factors:
  - name: model
    levels:
      - name: ABLE
      - name: TTA
        options: {model: {prosthesis: {side: right}}}
        guess: ABLE
  - name: amplitude
    path: noise.amplitude_nm
    values: [0.0, 0.1, 1.0, 10.0]
    chain: true
on_guess_failure: skip
