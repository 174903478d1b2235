# alignment_3d_pilot: studies/alignment_3d.yaml (chapter IV's alignment study in 3D gait) for its first
# two virtual subjects (the same seed, so the same bodies as subjects 0 and 1 there) on 20 collocation
# points instead of 60 and with eq 4.4-4.5's friction velocity v0 = 1e-3 m/s instead of the model's
# 1e-4, to try the chains and the report before the full study (the friction steps are the full study's;
# those not above 1e-3 are skipped).  2 subjects x 18 conditions = 36 jobs.
#
# Starts: ABLE from the shipped 20-point solution (start.guess reference_20, v0 1e-3 m/s) carried to the
# subject's body, the contact smoothed again (v0 0.01 -> 0.003 -> 1e-3 m/s); TTA/REF warm from ABLE,
# smoothed again in the same way;
# every misalignment warm from TTA/REF.  A failed job is solved again at tol 1e-6, then with IPOPT's
# adaptive barrier.
#
# NOT RUN WHOLE.  Run through dask on 2026-12-24 from 05:48 (scheduler and 2 workers on this 2-core
# machine, compiled point blocks; a benchmark shared the cores until 06:52) and stopped at 07:36, after 23 jobs:
#   subject 1: all 18 jobs solved (15 021 iterations, 1.8 h summed; EXR2 on its first retry);
#   subject 0: ABLE solved on the adaptive-barrier retry (its v0 0.01 step ran into 3000 iterations at
#   tol 1e-4 and 1e-6), TTA/REF failed (restoration failures on all three attempts), so its
#   misalignments fell back to cold starts from the reference data (INR1, INR2 and EXR1 solved so,
#   1348-2145 iterations, before the stop).  Since then TTA/REF smooths the contact again from ABLE (the level's
#   start.warm_friction_velocities_m_per_s; subject 0's REF solved that way in 552 + 235 + 527
#   iterations), which changes the ids of every TTA job: the same command re-runs all but the two ABLE
#   jobs.
# Subject 1's jobs took 2-15 min (110-880 s), 1.8 h summed; the pilot needs about 4 h on one core, 2 h
# with 2 workers.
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
