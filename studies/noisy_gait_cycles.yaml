# noisy_gait_cycles: the convergence analysis of section 6.5 (figure 45). The noisy torque-driven
# gait of noisy_gait.yaml at 10 N m, over N_s = 1, 2, 5, 10 and 20 half cycles, each from five noise
# samples (replicates: the seed draws the noise), through the amplitudes 0 -> 1 -> 5 -> 10 N m.
# The report's cycle_convergence table and figure give, per N_s and amplitude, the lowest objective
# over the samples (figure 45, top) and the mean swing clearance of that best solution (bottom).
# N_s = 20 solves its series with warm-start settings (its level's solver options; the noisy_gait
# task keeps IPOPT's barrier start for the deterministic start chain): with IPOPT's defaults two of
# its noise-free jobs ran 26 min each without finishing.  N_s = 1-10 keep IPOPT's defaults, the
# settings they were run with; re-solved warm from the same guesses, every 10-cycle step took at
# most 20 s and the best objective of every N_s at 10 N m was the same (20 of the 60 noisy steps
# ended at other local optima, -1.0 % to +1.1 %).
# Measured at IPOPT's tol 1e-4 (2026-12-16, 2 cores shared with other runs, --jobs 2): N_s = 1-10,
# 80 of 80 solved in 110 min wall in two sittings (job times 2 h 2 min, 87 % of it N_s = 10; most
# 10-cycle steps 20-124 s, 4 of 15 took 878-1800 s); N_s = 20, 17 of 20 solved in 18 min 46 s
# (one 1 N m step ended Restoration_Failed after 233 iterations, 875 s, and its chain was skipped;
# the other noisy steps took 14-58 s).
# Best objective at 10 N m: 1.003, 1.030, 1.049, 1.041, 1.052 (4 samples) for N_s = 1, 2, 5, 10, 20
# (deterministic 1.028); mean swing clearance of the best: 0.93, 0.62, 0.65, 1.09, 1.24 mm.
# Measured at the default tol 1e-8 (2026-12-16, `gaitstudy run` --jobs 2 on this 2-core machine):
# 100 of 100 solved in 24 min 18 s wall (job times 48 min: N_s = 20 31 min, N_s = 10 11 min; the
# longest step 468 s), 5 of them (four 20-cycle steps at 1 N m, one at 5 N m) ending "Solved To
# Acceptable Level".  Best objective at 10 N m over the 5 samples: 1.034, 1.035, 1.049, 1.041, 1.054
# for N_s = 1, 2, 5, 10, 20; deterministic 1.059 (gains held at 0; the noisy levels have the gains
# free, which is why 1 N m reaches 1.027-1.054: the deterministic series re-solved warm from the
# 0.1 N m solution of noisy_gait with the gains at 0 ends at 1.055, not 1.027).  Mean swing clearance
# of the best at 10 N m: 1.00, 0.68, 0.66, 1.09, 1.12 mm.  As at 1e-4 the best objective settles
# from N_s = 5 on (1.041-1.054; the text's figure 45: converged after five cycles).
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
    levels:
      - {name: "1", options: {noise: {cycles: 1}}}
      - {name: "2", options: {noise: {cycles: 2}}}
      - {name: "5", options: {noise: {cycles: 5}}}
      - {name: "10", options: {noise: {cycles: 10}}}
      - name: "20"
        options:
          noise: {cycles: 20}
          solver: {mu_init: 1.0e-4, bound_push: 1.0e-8, bound_frac: 1.0e-8}
  - name: amplitude
    path: noise.amplitude_nm
    values: [0.0, 1.0, 5.0, 10.0]
    chain: true
replicates: 5
on_guess_failure: skip
