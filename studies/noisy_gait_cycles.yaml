# noisy_gait_cycles: the convergence analysis of section 6.5 (figure 45). The noisy torque-driven
# gait of noisy_gait.yaml at 10 N m, over N_s = 1, 2, 5 and 10 half cycles, each from five noise
# samples (replicates: the seed draws the noise), through the amplitudes 0 -> 1 -> 5 -> 10 N m.
# The report's replicate table gives the lowest objective per N_s (figure 45, top) and its
# descriptives the swing clearance of that best solution (bottom).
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
