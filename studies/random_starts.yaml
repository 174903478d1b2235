# random_starts: chapter V's gait experiment (section 5.3.2, Tables VIII and IX, figure 36).
#
# One subject (1.80 m, 75 kg), 1.325 m/s, half a gait cycle with the left/right periodicity of eq 5.27c,
# 30 collocation points per half cycle (backward Euler), free cycle duration.  Objectives: metabolic
# rate per time normalised by body mass (eq 5.27a, W/kg; metabolic_per: time) of the smooth models
# Umberger, Bhargava, Houdijk and Lichtwark (section 5.2, C2 forms), and effort as eq 5.26, the sum
# over the 16 muscles of the mean squared activation (effort_of: activations; weight 16 because our
# effort term averages over the muscles).  Each objective from 25 random initial guesses (replicates,
# seeded from the spec); a failed step skips the rest of its chain (on_guess_failure: skip).
#
# The schedule.  The dissertation solves three problems per start: (W_reg, epsilon) = (0.012, 1e-2) from
# the random guess, then (1.2e-4, 1e-2), then (0, 1e-3) (eq 2.17 regularisation, eq 5.13-5.17 smoothing).
# Measured here (30 points, 1000-1500 iterations per step): from random guesses the first problem ended
# at the iteration limit for 7 of 8 metabolic starts (Umberger 2/2, Houdijk 2/2, Lichtwark 1/2,
# uniform and random_gait guesses alike; IPOPT's barrier problem stalls at mu 10^-2.5 with the dual
# infeasibility near 1-4), and from a converged effort solution Houdijk still did not converge at
# epsilon 1e-2 in 1500 iterations, but did at epsilon 1 (57 iterations) and 0.1 (168).  An epsilon of
# 1e-2 on the CE power (W/kg, values of hundreds) and the normalised velocity makes the objective nearly
# as kinked as the original.  Hence six steps, the last three the dissertation's:
#   S1  W_reg 0.012,   epsilon 1      from the random guess, IPOPT defaults
#   S2  W_reg 0.012,   epsilon 0.1    from S1 } warm starts: mu_init 1e-4, bound_push = bound_frac = 1e-8
#   S3  W_reg 0.012,   epsilon 0.01   from S2 }
#   S4  W_reg 1.2e-4,  epsilon 0.01   from S3 }
#   S5  W_reg 0,       epsilon 0.003  from S4 }
#   S6  W_reg 0,       epsilon 0.001  from S5 }
# IPOPT's defaults (mu_init 0.1, bound_push/frac 0.01) move a warm start away from the previous
# optimum.  Houdijk, two random starts through S1-S4 at 1500 iterations per step: with the defaults one
# chain failed at S2 and one at S3; with mu_init 1e-3 one failed at S3 and one at S4; with the warm
# settings above every step converged (107-1042 iterations).
# (for effort, epsilon does nothing: S2 and S3 re-solve S1's problem).
#
# The random guess is random_gait (gaitstudy.ocp.guess): a random periodic gait (random two-harmonic
# Fourier series of the joint angles and excitations, left leg half a cycle behind the right, feet on the
# ground, consistent velocities).  It uses no solution of any problem.  Measured on effort over the
# excitations (W_reg 0.012, 30 points): the uniform guess ('random': independent values at every point)
# took 948-1087 iterations (35-45 s) and ended two of four starts at objectives 8-30 times the common
# one; a prototype of random_gait took 379-873 (18-49 s).  In the run below (effort over activations)
# EFFORT/S1 took 401-1128 iterations, and 3 of 10 ended in poorer minima (1.98-4.59, the rest
# 0.350-0.355).
#
# Measured (2026-12-15, 10 of the 25 replicates, `gaitstudy run` --jobs 2 on this 2-core machine: 300
# jobs in 48 min + 4 min): every S1 converged (50/50); chains completed through S6 for effort 10/10,
# Lichtwark 10/10, Bhargava 9/10, Houdijk 7/10, Umberger 0/10 (7 at the iteration limit in S5, 3
# earlier); the dissertation: 24, 25, 22, 22 and 3 of 25.  Without regularisation (S5, S6) one effort and
# one Bhargava chain found an "optimum" with joint velocities of 33-35 rad/s and a negative net CE
# power (-0.9 and -4.2 W/kg: energy from the discretisation error, about 1 rad of joint motion per step);
# the report leaves such solutions out of the Table IX analogue (ce_power_net_w_per_kg < 0), as the
# dissertation rejected its lowest solutions for the same reason.
#
# The retry (2026-12-16).  Umberger's S5 from the seven stored S4 solutions of that run, re-solved
# alone: with the warm monotone start 0 of 7 converged (3000 iterations, mu stuck at 1e-4, dual
# infeasibility near 1); with mu_strategy adaptive 7 of 7 (263-2515 iterations).  But adaptive for
# every S5/S6 left 2 of 9 Houdijk/Bhargava S5 steps at the limit that the monotone start solves, so it
# is a retry: a failed step is solved once more from the same start with mu_strategy adaptive.  Run
# with `replicates: 10` (--jobs 2, 1 h 9 min wall, job times 8070 s; the seeds differ from the run
# above because the retry is part of the spec): 282 solved, 12 failed, 6 skipped; 21 steps retried, 9
# of them then solved.  Chains completed through S6: effort 10, Lichtwark 10, Bhargava 8, Houdijk 7,
# Umberger 3 (S5 6/10, S6 3 of the 6); 4 of 50 S1 random starts needed the retry.
#
# The permuting scaling (2026-12-16).  With MUMPS's permuting scaling off (solver
# mumps_permuting_scaling 0, since then in the solver presets) a factorisation takes 8.8 instead of
# 41.6 ms at a random start (same iterates); near an optimum (S5) both take 8-9 ms.  Run with
# `replicates: 10` as above (the seeds differ again: the preset changed): 54 min wall, job times 6383 s
# (S1 1226 s, was 2434; S5 1293, S6 2300); 293 solved, 6 failed, 1 skipped; 13 steps retried, 7 of
# them then solved.  Chains completed through S6: effort 10, Lichtwark 10, Houdijk 10, Bhargava 9,
# Umberger 5 (S5 9/10, S6 5 of the 9).
#
# Second-order corrections off (2026-12-16; solver max_soc 0, since then in the solver presets).
# IPOPT's second-order corrections shortened the Newton steps near a solution: Umberger's S5 from
# five stored S4 solutions took 199-1692 instead of 628-2391 iterations, and the one that had failed
# (twice 3000) solved in 286.  The full study, 25 replicates (`gaitstudy run` --jobs 2 on this 2-core
# machine): 50 min 13 s wall, job times 5973 s (S1 2916 s, S2 291, S3 494, S4 607, S5 703, S6 962;
# 2-worker efficiency 0.99); 750 of 750 jobs solved, 3 S1 starts (Lichtwark 2, Bhargava 1) by the
# retry.  Chains completed through S6: 25 of 25 for every objective (the dissertation: effort 24,
# Umberger 3, Bhargava 22, Houdijk 22, Lichtwark 25).  Resolved S6 solutions (net CE power >= 0)
# within 1 % of the best: effort 13 of 22 (0.1594), Umberger 12 of 24 (1.753; all 24 within 2 %),
# Bhargava 19 of 23 (1.791), Houdijk 14 of 23 (1.401), Lichtwark 22 of 25 (2.899).
#
# At the default tol 1e-8 (2026-12-17; the runs above were at tol 1e-4, the default until 2026-12-16).
# The full study, 25 replicates (`gaitstudy run` --jobs 2 on this 2-core machine): 45 min 4 s wall, job
# times 5388 s (S1 2339 s, S2 323, S3 472, S4 713, S5 705, S6 835; median iterations 727, 105, 180,
# 228, 216, 272); 750 of 750 solved, none by the retry.  Chains completed through S6: 25 of 25 for every
# objective.  Resolved S6 solutions (net CE power >= 0) within 1 % of the best: effort 14 of 22 (0.1541),
# Umberger 1 of 24 (1.651, 5.5 % below the next optimum, 1.748, within 1 % of which lie 14), Bhargava
# 22 of 24 (1.786), Houdijk 14 of 24 (1.396), Lichtwark 20 of 24 (2.900).  Against tol 1e-4 the best
# optima are lower for effort (3.3 %), Umberger (5.8 %), Bhargava and Houdijk (0.3-0.4 %), and equal for
# Lichtwark (2.900 against 2.899).  Rated by each original model (Table IX analogue, W/kg) the
# best solution of each objective is the lowest under its own model: Umberger 1.558, Bhargava 1.745,
# Houdijk 1.363, Lichtwark 2.840.
#
# `gaitstudy report` writes the Table VIII analogue (status x condition), the replicates table
# (successes, best objective, how many within 1 % of it), the Table IX analogue (the best S6 solution of
# each objective rated by every original model, W/kg) and the figure 36 analogues (joint angles with
# Winter's band, excitations, muscle use).
#
name: random_starts
description: chapter V, effort and four smooth metabolic models from 25 random starts each
task: gait
options:
  model: {preset: gait2d}
  solver: {preset: default}
  problem:
    nodes: 30
    scheme: backward_euler
    cycle: half
    speed_m_per_s: 1.325
    metabolic_per: time
    effort_of: activations
  start: {guess: random_gait, speeds: []}
subjects:
  explicit: [{height_m: 1.80, mass_kg: 75.0}]
factors:
  - name: objective_model
    levels:
      - {name: EFFORT, options: {problem: {weights: {effort: 16.0}}}}
      - {name: UMBERGER, options: {problem: {weights: {metabolic: 1.0}, metabolic_model: umberger}}}
      - {name: BHARGAVA, options: {problem: {weights: {metabolic: 1.0}, metabolic_model: bhargava}}}
      - {name: HOUDIJK, options: {problem: {weights: {metabolic: 1.0}, metabolic_model: houdijk}}}
      - {name: LICHTWARK, options: {problem: {weights: {metabolic: 1.0}, metabolic_model: lichtwark}}}
  - name: step
    levels:
      - name: S1
        options: {problem: {weights: {regularisation: 0.012}, metabolic_epsilon: 1.0}}
      - name: S2
        options: {problem: {weights: {regularisation: 0.012}, metabolic_epsilon: 0.1},
                  solver: &warm {mu_init: 1.0e-4, bound_push: 1.0e-8, bound_frac: 1.0e-8}}
        guess: S1
      - name: S3
        options: {problem: {weights: {regularisation: 0.012}, metabolic_epsilon: 0.01}, solver: *warm}
        guess: S2
      - name: S4
        options: {problem: {weights: {regularisation: 0.00012}, metabolic_epsilon: 0.01}, solver: *warm}
        guess: S3
      - name: S5
        options: {problem: {weights: {regularisation: 0.0}, metabolic_epsilon: 0.003}, solver: *warm}
        guess: S4
      - name: S6
        options: {problem: {weights: {regularisation: 0.0}, metabolic_epsilon: 0.001}, solver: *warm}
        guess: S5
replicates: 25
on_guess_failure: skip
# A failed step is solved once more with IPOPT's adaptive barrier update (see the header).
retry: [{solver: {mu_strategy: adaptive}}]
