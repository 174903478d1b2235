# standing_3d: chapter IV's knee alignments (Table III) in static standing of the 3D model.
#
# Model: Hamner's 33-DOF, 92-muscle model with the chapter IV changes (gaitstudy.model.osim.gait3d,
# section 4.2.1), standing solved with IPOPT (gaitstudy.model.osim.standing: static equilibrium with
# ground contact, isometric fibres, minimum sum a^2 plus a small posture regularisation).  Task
# standing3d (gaitstudy.tasks.standing3d; options reference: gaitstudy.tasks.options.standing3d).
#
# Subjects: two bodies as a factor (the study schema's virtual subjects belong to the gait tasks, so
# the 3D body is the option `subject`, scaled as section 4.2.3 does: height sqrt(mass / BMI)): S1 the
# mean body of section 4.2.3 (75 kg, BMI 23 kg/m^2, 1.806 m), S2 a lighter, shorter one (65 kg,
# BMI 21 kg/m^2, 1.759 m).  Muscle parameters keep their file values (no +-5 % factors).
#
# Conditions (Table III): ABLE, TTA/REF (right transtibial prosthesis, 600 N m/rad and 15 N m s/rad ankle,
# reference alignment), then every misalignment warm-started from the subject's REF (section 4.2.3):
# internal/external rotation INR1/INR2, EXR1/EXR2 (+-5/10 deg), abduction/adduction ABD1/ABD2,
# ADD1/ADD2 (+-5/10 deg), flexion/extension FLE1/FLE2, EXT1/EXT2 (+-5/10 deg) and lateral/medial
# translation LTR1/LTR2, MTR1/MTR2 (+-5/20 mm).  As in section 4.2.3, ABLE (able-bodied) starts cold
# and TTA/REF from the subject's ABLE posture.  Every job also solves from the cold starts and keeps the
# lowest sum a^2 (start.keep: lowest; standing has local optima).  Signs: the field
# descriptions of gaitstudy.tasks.options.standing3d.AlignmentOptions (+ = flexion, abduction
# (valgus), internal rotation, anterior, lateral).
#
# 2 subjects x (1 ABLE + 17 TTA) = 36 jobs.
#
# Run whole on 2026-12-23 (`gaitstudy run studies/standing_3d.yaml --jobs 2`, 2 cores shared with other
# work): 36 of 36 solved in 4 min 10 s wall, job times 490 s in all (median 13.8 s: three to four IPOPT
# solves per job, 8-22 s), total vertical GRF 1 BW to 1e-13, model residual below 1e-10.  The vertical
# GRF splits evenly (prosthetic side 0.497-0.511 BW) for ABLE, REF, the rotations, the translations,
# ABD1/ABD2 (0.505/0.509) and ADD1 (0.491); ADD2, FLE1 and FLE2 unload the prosthesis (0.46 BW) with a
# flexed prosthetic knee (-15 to -26 deg) and a higher sum a^2 (0.0044-0.0054 against 0.0030 for REF).
# S2/TTA/FLE2 ends, from every start (REF, both cold starts; FLE1 tried by hand), in a one-legged stance on the
# prosthesis (0.99 BW, trunk leaning 35 deg, sum a^2 0.0197): a local optimum, not a two-footed posture.
name: standing_3d
description: chapter IV knee alignments (Table III) in 3D static standing, 2 bodies x 18 conditions
task: standing3d
options:
  model: {prosthesis: none}
  solver: {tol: 1.0e-9, max_iter: 1000}
  start: {guess: reference_body, keep: lowest}
factors:
  - name: body
    levels:
      - {name: S1, options: {subject: {mass_kg: 75, bmi_kg_per_m2: 23}}}
      - {name: S2, options: {subject: {mass_kg: 65, bmi_kg_per_m2: 21}}}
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
reference: S1/TTA/REF
