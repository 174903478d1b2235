# alignment_3d_pilot: studies/alignment_3d.yaml (chapter IV's alignment study in 3D gait) for its first
# two virtual subjects (the same seed, so the same bodies as subjects 0 and 1 there) on 20 collocation
# points instead of 60 and with eq 4.4-4.5's friction velocity v0 = 1e-3 m/s instead of the model's
# 1e-4, to try the chains and the report before the full study (the friction steps are the full study's;
# those not above 1e-3 are skipped).  2 subjects x 18 conditions = 36 jobs.
#
# NOT RUN WHOLE.  Run through dask (2026-12-24, 2 workers on this 2-core machine, compiled point blocks,
# shared with other work) and stopped after 15 of 36 jobs: subject 0's ABLE and REF solved, and 10 of
# the 12 misalignments run (EXT1 and FLE2 ended in restoration failures, on the tol 1e-6 retry too);
# subject 1's ABLE failed (its v0 0.01 step ran into 3000 iterations, on the retry too), so its jobs
# fall back to cold starts.
# Earlier measurements on subject 0 (2026-12-24, one job at a time, the other core busy; IPOPT tol 1e-4,
# about 0.35 s per iteration at 20 points in CasADi's virtual machine):
#   ABLE      cold, friction steps 0.1 -> 0.03 -> 0.01 -> 0.003 -> 1e-3 m/s: 758, 52, 103, 304, 358
#             iterations (279, 16, 34, 105, 123 s), 574 s in all, objective 0.504.  Continued to the
#             model's 1e-4, the 3e-4 step took 945 iterations (332 s) and the 1e-4 step ended in IPOPT's
#             restoration failure, hence v0 = 1e-3 here.
#   TTA/REF   warm from ABLE: 2214 iterations, 761 s, objective 0.370 (the prosthesis changes the gait).
#   TTA/FLE2  warm from REF: 1464 iterations, 592 s, objective 0.467.
#   TTA/ADD2  warm from REF: restoration failure after 146 iterations (80 s), also with IPOPT's cold
#             barrier start (mu_init 0.1, bound_push = bound_frac = 0.01: 899 iterations); at tol 1e-6 it
#             solved (973 iterations, 322 s, objective 0.353), hence the retry below.  (FLE2 at tol 1e-6
#             did not converge in 3000 iterations, so tol 1e-6 is the retry and not the default.)
# So a job takes about 5-13 min here and the pilot about 6 h on one core (3 h with --jobs 2).
name: alignment_3d_pilot
description: pilot of alignment_3d, 2 virtual subjects x 18 conditions on 20 collocation points
task: gait3d
options:
  model: {friction_velocity_m_per_s: 1.0e-3}
  problem: {nodes: 20, scheme: backward_euler, speed_m_per_s: 1.0}
  start: {friction_velocities_m_per_s: [0.1, 0.03, 0.01, 0.003, 0.001, 5.0e-4, 3.0e-4, 2.0e-4, 1.5e-4]}
subjects:
  count: 2
  seed: 4
  mass_kg: {mean: 75, sd: 10}
  bmi_kg_per_m2: {mean: 23, sd: 2.7}
  muscle_sd: 0.05
factors:
  - name: model
    levels:
      - name: ABLE
      - name: TTA
        options: {model: {prosthesis: right}}
        guess: ABLE
  - name: alignment
    within: {model: [TTA]}
    levels:
      - name: REF
      - {name: INR1, options: {model: {alignment: {rotation_deg: 5}}}, guess: REF}
      - {name: INR2, options: {model: {alignment: {rotation_deg: 10}}}, guess: REF}
      - {name: EXR1, options: {model: {alignment: {rotation_deg: -5}}}, guess: REF}
      - {name: EXR2, options: {model: {alignment: {rotation_deg: -10}}}, guess: REF}
      - {name: ABD1, options: {model: {alignment: {abduction_deg: 5}}}, guess: REF}
      - {name: ABD2, options: {model: {alignment: {abduction_deg: 10}}}, guess: REF}
      - {name: ADD1, options: {model: {alignment: {abduction_deg: -5}}}, guess: REF}
      - {name: ADD2, options: {model: {alignment: {abduction_deg: -10}}}, guess: REF}
      - {name: FLE1, options: {model: {alignment: {flexion_deg: 5}}}, guess: REF}
      - {name: FLE2, options: {model: {alignment: {flexion_deg: 10}}}, guess: REF}
      - {name: EXT1, options: {model: {alignment: {flexion_deg: -5}}}, guess: REF}
      - {name: EXT2, options: {model: {alignment: {flexion_deg: -10}}}, guess: REF}
      - {name: LTR1, options: {model: {alignment: {lateral_mm: 5}}}, guess: REF}
      - {name: LTR2, options: {model: {alignment: {lateral_mm: 20}}}, guess: REF}
      - {name: MTR1, options: {model: {alignment: {lateral_mm: -5}}}, guess: REF}
      - {name: MTR2, options: {model: {alignment: {lateral_mm: -20}}}, guess: REF}
reference: TTA/REF
retry:
  - {solver: {tol: 1.0e-6}}
analysis:
  outcomes: [peak_hip_flexion_r_deg, peak_hip_extension_r_deg, peak_hip_adduction_r_deg, peak_hip_abduction_r_deg,
             peak_hip_internal_rotation_r_deg, peak_hip_external_rotation_r_deg, peak_hip_force_l_n_per_kg,
             peak_knee_force_l_n_per_kg, peak_knee_abduction_moment_r_nm_per_kg_m]
  alpha: 0.05
  correction: bonferroni
