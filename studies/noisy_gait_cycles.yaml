# noisy_gait_cycles: the convergence analysis of section 6.5 (figure 45). The noisy torque-driven
# gait of noisy_gait.yaml at 10 N m, over N_s = 1, 2, 5 and 10 half cycles, each from five noise
# samples (replicates: the seed draws the noise), through the amplitudes 0 -> 1 -> 5 -> 10 N m.
# The report's cycle_convergence table and figure give, per N_s and amplitude, the lowest objective
# over the samples (figure 45, top) and the mean swing clearance of that best solution (bottom).
# N_s = 20 (the issue's list) is left out: two of its noise-free jobs ran 26 min each (two at once on
# 2 cores) without finishing, against 1-2 min at N_s = 10.
# Measured (2026-12-16, 2 cores shared with other runs): 80 of 80 solved, 110 min wall in two sittings
# with --jobs 2 (sum of job times 2 h 2 min, 87 % of it N_s = 10).  Best objective at 10 N m: 1.003,
# 1.030, 1.049, 1.041 for N_s = 1, 2, 5, 10 (deterministic 1.028); mean swing clearance of the best:
# 0.93, 0.62, 0.65, 1.09 mm.  Most 10-cycle steps take 20-124 s; 4 of 15 took 878-1800 s.  Re-solved
# from the same guesses with warm-start settings (solver: {mu_init: 1.0e-4, bound_push: 1.0e-8,
# bound_frac: 1.0e-8}, for the noisy levels only) every 10-cycle step took at most 20 s, and the best
# objective of every N_s at 10 N m was the same; 20 of the 60 steps ended at other local optima
# (-1.0 % to +1.1 %).  This file keeps IPOPT's defaults, the settings of the run above.
name: noisy_gait_cycles
description: section 6.5 convergence over the number of half cycles, 5 noise samples at 10 N m
task: noisy_gait
options:
  model: {preset: gait2d_torques}
  problem:
    nodes: 30
    cycle: half
    scheme: backward_euler
    speed_m_per_s: 1.325
    weights: {tracking: 1.0, effort: 0.001}
  start: {guess: standing}
  noise: {distribution: uniform, feedback: shared}
factors:
  - name: cycles
    path: noise.cycles
    values: [1, 2, 5, 10]
  - name: amplitude
    path: noise.amplitude_nm
    values: [0.0, 1.0, 5.0, 10.0]
    chain: true
replicates: 5
on_guess_failure: skip
