# noisy_gait: section 6.5 (chapter VI). The torque-driven model walks 10 consecutive half cycles
# (30 points each, backward Euler) under uniform noise on the six joint moments, one value per point
# and joint (one sample, noise seed 0, scaled by the amplitude), with one open-loop torque profile
# that every half cycle repeats (mirrored) and one shared PD feedback (eq 6.29); objective eq 6.30
# (tracking of Winter's joint angles, GRFs and duration, plus W_torque = 0.001 times the mean squared
# torque), periodic through eq 6.32.
# Noise continuation: amplitude 0 (the deterministic gait, repeated; gains held at 0) warm-starts
# 0.1 N m, and so on up to 100 N m; a level that fails ends the chain (on_guess_failure: skip).
# Outcomes: swing clearance (mean and extremes over the 10 swings, scuff fraction), gains, objective;
# report figure foot_clearance: heel and toe height curves per amplitude (figure 44).
# Measured at IPOPT's tol 1e-4 (2026-12-15, 2 cores shared with other runs): 9 of 9 solved in 59 min
# (50 and 100 N m: 1529 and 2925 iterations, 53 min of it; the others 11-155 s).  Lowest mid-swing
# clearance 0.83 mm without noise (the text: exactly zero); the highest swing grows with the amplitude
# (1.7, 6.5, 11, 35 mm at 1, 5, 10, 20 N m) but the mean does not: from 5 N m on 30-70 % of the swings
# scuff the ground (all at 50 and 100 N m), where the text finds the clearance growing.
# Measured at the default tol 1e-8 (2026-12-16, `gaitstudy run` --jobs 1, the other core busy): 9 of 9
# solved in 2 min 4 s (the deterministic start 1651 iterations, 24 s; 100 N m 195 iterations, 37 s;
# the others 23-144 iterations, 3-28 s).  Lowest mid-swing clearance 0.91 mm without noise; the
# highest swing 1.1, 1.7, 2.6, 3.4, 7.0 and 11.9 mm at 1, 5, 10, 20, 50 and 100 N m, the mean 0.84,
# 0.98, 1.21, 1.20, 1.85 and 2.10 mm; no swing scuffs up to 20 N m, 3 of 10 at 50 and at 100 N m.  So
# at this tolerance the mean clearance grows with the amplitude, as in the text's figure 44.  The
# derivative gain, a damping, sits at its bound (Kd = -100 N m s/rad, noise.max_gain_d) at every
# amplitude, Kp 25-71 N m/rad; objective 1.059 without noise, 1.027-1.050 up to 10 N m, 3.66 at 100 N m.
name: noisy_gait
description: section 6.5, torque-driven gait over 10 half cycles under joint-moment noise, 0-100 N m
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
  noise: {cycles: 10, distribution: uniform, feedback: shared, seed: 0}
factors:
  - name: amplitude
    path: noise.amplitude_nm
    values: [0.0, 0.1, 0.5, 1.0, 5.0, 10.0, 20.0, 50.0, 100.0]
    chain: true
on_guess_failure: skip
