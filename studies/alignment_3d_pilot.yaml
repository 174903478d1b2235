# alignment_3d_pilot: studies/alignment_3d.yaml (chapter IV's alignment study in 3D gait) for its first
# two virtual subjects (the same seed, so the same bodies as subjects 0 and 1 there) on 20 collocation
# points instead of 60 and with eq 4.4-4.5's friction velocity v0 = 1e-3 m/s instead of the model's
# 1e-4, to try the chains and the report before the full study (the friction steps are the full study's;
# those not above 1e-3 are skipped).  2 subjects x 18 conditions = 36 jobs.
#
# Starts: ABLE from the shipped 20-point solution (start.guess reference_20, v0 1e-3 m/s) carried to the
# subject's body, the contact smoothed again (v0 0.01 -> 0.003 -> 1e-3 m/s); TTA/REF warm from ABLE,
# smoothed again in the same way; every misalignment warm from TTA/REF, the 10-degree frontal and sagittal
# ones (ABD2, ADD2, FLE2, EXT2) smoothed again too (from REF at v0 1e-3 they ended in restoration failures
# on all three attempts for one subject each).  A failed job is solved again at tol 1e-6, then with
# IPOPT's adaptive barrier.
#
# RUN WHOLE through dask (scheduler and 2 workers on this 2-core machine, compiled point blocks):
# 36 of 36 jobs solved, 37 580 iterations, 3.4 h of job time summed.  The two ABLE jobs ran on
# 2026-12-24 05:48-07:36 (subject 0's only on the adaptive-barrier retry: 6611 iterations, 40 min;
# subject 1's 1011 iterations, 10 min); the 34 TTA jobs 08:11-09:57 the same day (1 h 46 min wall, the
# cores shared with the test suite and experiments at times), 58-930 s a job.  From scratch with 2
# workers: about 2 h.  Report: gaitstudy report results/alignment_3d_pilot.  The family is nine of the
# full study's ten outcomes: the metabolic cost became an outcome of the gait3d task after this run.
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
        options: {start: {guess: reference_20, friction_velocities_m_per_s: [0.01, 0.003]}}
      - name: TTA
        options: {model: {prosthesis: right}}
        guess: ABLE
  - name: alignment
    within: {model: [TTA]}
    levels:
      - name: REF
        options: {start: &resmooth {warm_friction_velocities_m_per_s: [0.01, 0.003]}}
      - {name: INR1, options: {model: {alignment: {rotation_deg: 5}}}, guess: REF}
      - {name: INR2, options: {model: {alignment: {rotation_deg: 10}}}, guess: REF}
      - {name: EXR1, options: {model: {alignment: {rotation_deg: -5}}}, guess: REF}
      - {name: EXR2, options: {model: {alignment: {rotation_deg: -10}}}, guess: REF}
      - {name: ABD1, options: {model: {alignment: {abduction_deg: 5}}}, guess: REF}
      - {name: ABD2, options: {model: {alignment: {abduction_deg: 10}}, start: *resmooth}, guess: REF}
      - {name: ADD1, options: {model: {alignment: {abduction_deg: -5}}}, guess: REF}
      - {name: ADD2, options: {model: {alignment: {abduction_deg: -10}}, start: *resmooth}, guess: REF}
      - {name: FLE1, options: {model: {alignment: {flexion_deg: 5}}}, guess: REF}
      - {name: FLE2, options: {model: {alignment: {flexion_deg: 10}}, start: *resmooth}, guess: REF}
      - {name: EXT1, options: {model: {alignment: {flexion_deg: -5}}}, guess: REF}
      - {name: EXT2, options: {model: {alignment: {flexion_deg: -10}}, start: *resmooth}, guess: REF}
      - {name: LTR1, options: {model: {alignment: {lateral_mm: 5}}}, guess: REF}
      - {name: LTR2, options: {model: {alignment: {lateral_mm: 20}}}, guess: REF}
      - {name: MTR1, options: {model: {alignment: {lateral_mm: -5}}}, guess: REF}
      - {name: MTR2, options: {model: {alignment: {lateral_mm: -20}}}, guess: REF}
reference: TTA/REF
retry:
  - {solver: {tol: 1.0e-6}}
  - {solver: {mu_strategy: adaptive}}
analysis:
  outcomes: [peak_hip_flexion_r_deg, peak_hip_extension_r_deg, peak_hip_adduction_r_deg, peak_hip_abduction_r_deg,
             peak_hip_internal_rotation_r_deg, peak_hip_external_rotation_r_deg, peak_hip_force_l_n_per_kg,
             peak_knee_force_l_n_per_kg, peak_knee_abduction_moment_r_nm_per_kg_m]
  alpha: 0.05
  correction: bonferroni
