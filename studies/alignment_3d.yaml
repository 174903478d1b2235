# alignment_3d: chapter IV's prosthesis alignment study (section 4.2.3, Table III) in predictive 3D gait.
#
# Model: Hamner's 33-DOF, 92-muscle model with the chapter IV changes (gaitstudy.model.osim.gait3d,
# section 4.2.1), through the collocation core; task gait3d (gaitstudy.tasks.gait3d; options reference:
# gaitstudy.tasks.options.gait3d).  Every job: one full gait cycle at 1 m/s, 60 collocation points,
# backward Euler, free duration, objective eq 4.14 (tracking of the 3D reference's 17 angles and 6 GRF
# components + 150 x the volume-weighted effort + 0.5 x trunk velocity + 10 x shoulder adduction) and
# 1e-3 x eq 2.17's regularisation (the text's W_reg = 1 would be the objective on our unscaled states,
# gaitstudy.tasks.options.gait3d).
#
# Subjects (section 4.2.3): 20 virtual subjects, mass 75 +- 10 kg, BMI 23 +- 2.7 kg/m^2 (height
# sqrt(mass / BMI)), the six muscle parameters of each of the 46 muscle pairs (a muscle's left and
# right share a factor) varied with SD 5 %, drawn from each subject's own stream
# (gaitstudy.study.subjects.pair_factors), so all conditions of a subject have the same body.
#
# Conditions (Table III, 18 in all; the same layout and signs as studies/standing_3d.yaml): ABLE, TTA/REF
# (right transtibial prosthesis, 600 N m/rad and 15 N m s/rad ankle, reference alignment) and 16
# misalignments at the knee: internal/external rotation INR1/INR2, EXR1/EXR2 (+-5/10 deg),
# abduction/adduction ABD1/ABD2, ADD1/ADD2 (+-5/10 deg), flexion/extension FLE1/FLE2, EXT1/EXT2
# (+-5/10 deg) and lateral/medial translation LTR1/LTR2, MTR1/MTR2 (+-5/20 mm).  Signs: the field
# descriptions of gaitstudy.tasks.options.standing3d.AlignmentOptions (+ = flexion, abduction (valgus),
# internal rotation, anterior, lateral).  Starts (section 4.2.3): ABLE from the shipped 20-point
# able-bodied solution at v0 = 1e-3 m/s (start.guess reference_20, gaitstudy/data/README.md) carried to
# the subject's body and resampled to 60 points, then down the friction continuation (v0 0.01 -> 0.003 ->
# 1e-3 -> 5e-4 -> 3e-4 -> 2e-4 -> 1.5e-4 -> 1e-4 m/s: the contact smoothed again for the new body, as in
# the pilot; the text starts from standing; a cold chain from the 3D reference data did not converge for
# one of the pilot's subjects), TTA/REF warm from the subject's ABLE down the same steps from 0.01 m/s
# (start.warm_friction_velocities_m_per_s: in the pilot one subject's REF from its ABLE ended in
# restoration at v0 1e-3 and solved via 0.01 and 0.003), every misalignment warm from the subject's
# TTA/REF, all at the model's v0 = 1e-4 m/s; the 10-degree frontal and sagittal misalignments (ABD2, ADD2,
# FLE2, EXT2) down REF's steps again (in the pilot each ended in restoration failures from REF for one of
# the two subjects, on all three attempts, and solved that way).
# The friction steps are finer below 1e-3 than the core's default (ocp.continuation.FRICTION_VELOCITIES):
# at 20 points (studies/alignment_3d_pilot.yaml, subject 0) the default's 3e-4 -> 1e-4 step ended in a
# restoration failure, while 5e-4, 3e-4, 2e-4, 1.5e-4, 1e-4 from the 1e-3 solution all solved (704, 800,
# 1956, 1756 and 2876 iterations, 52 min).  A failed job is solved again at IPOPT tol 1e-6 (the pilot's
# TTA/ADD2: restoration failure at 1e-4, solved at 1e-6), and then with IPOPT's adaptive barrier.
# 20 subjects x 18 conditions = 360 jobs.
#
# Analysis (section 4.2.3, Table IV): repeated-measures ANOVA per outcome over the 18 conditions, post-hoc
# paired t-tests of every condition against TTA/REF, Bonferroni over the family.  The family is the
# text's ten variables, with the prosthesis on the right and the intact leg the left: the peak
# positive and negative hip angle in the three planes on the prosthesis side (hypothesis 1), the peak
# resultant hip and knee force of the intact leg (hypothesis 2; our intersegmental loads include the
# muscles' forces, so they are not the JointReaction contact loads of Table IV) and the peak knee
# abduction moment of the prosthesis side (hypothesis 3, N m/(kg m); x 100 is Table IV's unit) and the
# metabolic cost of transport (hypothesis 4, J/kg/m, basal rate excluded as in the text; the text does not
# name its model, this is Umberger's, OpenSim's probe, with the fibre types of gaitstudy/model/osim/
# fibre_types.py).  Bonferroni over ten at alpha 0.05 tests each at p < 0.005, the text's threshold.
#
# Cost (not run whole): at 20 points an IPOPT iteration takes 0.21 s with the point blocks compiled (0.35 s
# in CasADi's virtual machine; `gaitstudy bench gait3d`, 100 iterations from the reference data, one core),
# and the pilot's 36 jobs took 270-6600 iterations (median 790; 3.4 h summed).  At 60 points (bench gait3d,
# one core) ABLE from the shipped solution to v0 1e-3 took 998 iterations in 23 min and TTA/REF 884 in
# 22 min, 1.2-1.6 s an iteration, 80 % of it IPOPT's linear algebra with an inertia correction in almost
# every iteration; its TTA/INR2 warm from REF ended in a restoration failure (no retry in the bench).  So
# expect 6-50 min per misalignment, hours for ABLE and REF down to 1e-4, about 270 CPU hours for the 360
# jobs: 5.5 days on 2 cores, about 17 h on 16 workers (`gaitstudy run --scheduler`).  The first job of each model (ABLE, TTA) on a machine compiles its point
# blocks: about 7 min of gcc on 2 threads (11 min on a loaded machine), then cached.
name: alignment_3d
description: chapter IV prosthesis alignment (Table III) in 3D predictive gait, 20 virtual subjects x 18 conditions
task: gait3d
options:
  problem: {nodes: 60, scheme: backward_euler, speed_m_per_s: 1.0}
  start: {friction_velocities_m_per_s: [0.1, 0.03, 0.01, 0.003, 0.001, 5.0e-4, 3.0e-4, 2.0e-4, 1.5e-4]}
subjects:
  count: 20
  seed: 4
  mass_kg: {mean: 75, sd: 10}
  bmi_kg_per_m2: {mean: 23, sd: 2.7}
  muscle_sd: 0.05
factors:
  - name: model
    levels:
      - name: ABLE
        options: {start: {guess: reference_20,
                          friction_velocities_m_per_s: [0.01, 0.003, 0.001, 5.0e-4, 3.0e-4, 2.0e-4, 1.5e-4]}}
      - name: TTA
        options: {model: {prosthesis: right}}
        guess: ABLE
  - name: alignment
    within: {model: [TTA]}
    levels:
      - name: REF
        options: {start: &resmooth {warm_friction_velocities_m_per_s: [0.01, 0.003, 0.001, 5.0e-4, 3.0e-4, 2.0e-4, 1.5e-4]}}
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
             peak_knee_force_l_n_per_kg, peak_knee_abduction_moment_r_nm_per_kg_m, cost_of_transport_umberger_j_per_kg_m]
  alpha: 0.05
  correction: bonferroni
