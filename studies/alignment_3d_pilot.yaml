# alignment_3d_pilot: studies/alignment_3d.yaml (chapter IV's alignment study in 3D gait) for its first
# two virtual subjects (the same seed, so the same bodies as subjects 0 and 1 there) on 20 collocation
# points instead of 60, to try the chain and the report before the full study.
# 2 subjects x 18 conditions = 36 jobs.
#
# NOT RUN WHOLE (2026-12-24).  Measured on subject 0 alone, one job at a time on a shared 2-core machine
# (CasADi's virtual machine: the 3D point derivatives are too large to compile): ABLE from the reference
# data reached v0 = 1e-3 m/s through the friction continuation in 1575 IPOPT iterations (574 s; the first
# step, v0 = 0.1, 758 iterations, 279-287 s) but ended in restoration at 3e-4 / 1e-4 (2682 iterations,
# 975 s); TTA/REF from that ABLE (both at 1e-3) took 2214 iterations, 761 s.  At these rates the 36 jobs
# would take about 6 hours on one core; the chain does not yet reach the model's v0 on 20 points.
name: alignment_3d_pilot
description: pilot of alignment_3d, 2 virtual subjects x 18 conditions on 20 collocation points
task: gait3d
options:
  problem: {nodes: 20, scheme: backward_euler, speed_m_per_s: 1.0}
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
analysis:
  outcomes: [peak_hip_flexion_r_deg, peak_hip_extension_r_deg, peak_hip_adduction_r_deg, peak_hip_abduction_r_deg,
             peak_hip_internal_rotation_r_deg, peak_hip_external_rotation_r_deg, peak_hip_force_l_n_per_kg,
             peak_knee_force_l_n_per_kg, peak_knee_abduction_moment_r_nm_per_kg_m]
  alpha: 0.05
  correction: bonferroni
