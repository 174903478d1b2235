# alignment: chapter IV (prosthesis alignment) as a population study on the planar model.
#
# 20 virtual subjects (section 4.2.3: mass 75 +- 10 kg, BMI 23 +- 2.7 kg/m^2, height from both, six
# muscle parameters per muscle varied with SD 5 %), seeded.  Every job: 1.0 m/s, 60 collocation points
# over a full cycle, backward Euler, tracking of Winter's data + 10 x effort (eq 3.2; W_effort = 10 is
# chapter III's value for this 16-muscle model, chapter IV's W_eff = 150 belongs to its 92-muscle 3D
# model and volume-weighted effort, eq 4.14c).
#
# No regularisation term, although section 4.2.3 adds eq 2.17 with W_reg = 1: our eq 2.17 acts on the
# unscaled states and controls (velocities in rad/s and m/s), where it is about 130 for a normal gait
# against tracking + 10 effort of about 0.35, so W_reg = 1 makes it the objective.  Measured on two
# pilots (2 subjects x all conditions, once with W_reg = 1 and once without): with W_reg = 1 the ABLE
# gaits stay within 1 SD of Winter's hip angle for only 12-18 % of the cycle, have no hip extension and
# -33 to -36 deg knee flexion, one has no alternating foot contact, every job costs 5.4-7.1 J/kg/m, and
# chained and direct warm starts reach optima up to 0.8 apart; without it all 28 jobs succeed, the ABLE
# hip angle is within 1 SD over 97-100 % of the cycle, knee flexion -64 deg, 2.2-2.5 J/kg/m.
#
# Conditions (Table III, the sagittal part): ABLE, solved for each subject from static standing through
# the speed continuation 0.5 -> 1.0 m/s on the 10-point coarse mesh, then on the 60 points (section
# 4.2.3: "from a standing initial guess for each virtual subject"; ocp.continuation); TTA/REF (right
# transtibial prosthesis, chapter III's 600 N m/rad and 15 N m s/rad ankle) warm-started from the
# subject's ABLE; flexion FLE1/FLE2 (5/10 deg) and extension EXT1/EXT2 (-5/-10 deg) of the socket,
# applied at the knee as chapter IV does; and the sagittal analogue of the translation conditions,
# anterior ANT1/ANT2 (+5/+20 mm) and posterior POS1/POS2 (-5/-20 mm) along the socket's x-axis.  Every
# misaligned condition is warm-started directly from the subject's REF (section 4.2.3).  The pilot
# without regularisation also solved FLE2, EXT2, ANT2 and POS2 chained (REF -> X1 -> X2): the eight
# chained optima equal the direct ones to within 4e-5 in the objective (IPOPT tol 1e-4) and the direct
# starts took fewer iterations in 6 of 8 (median 88 against 105); direct starts also let a subject's
# eight misaligned conditions run in parallel.  Reference of the post-hoc tests: TTA/REF.
#
# Run whole at IPOPT tol 1e-8 (the default since 2026-12-16; 2026-12-16, `gaitstudy run
# studies/alignment.yaml --jobs 2`, 2 cores): 200 of 200 solved in 12 min 55 s wall (the first run at tol
# 1e-4, direct chain on 60 points: 17 min 22 s), job times 1534 s in all; ABLE median 9.6 s (5.8-26.1
# s, 741 iterations), the TTA conditions median 5.7 s (2.8-91.4 s, 160 iterations).  One job, subject 12
# POS1, ended at 3000 iterations with second-order corrections off and solved in its first retry
# (max_soc 4: 192 iterations in a separate test, 0.944686).  Against the tol 1e-4 run the prosthetic-side
# outcomes moved by at most 0.2 deg, 0.08 BW and 0.12 J/kg/m (every cost 0.09-0.12 lower), with the same
# significance pattern.  The ABLE optima from standing equal those from Winter's data (`start: {guess:
# winter, speeds: []}`, 4.9 s median) to 4 digits for 14 of 20 subjects; Winter's are 0.05-6.4 % lower
# for 5 and standing's 0.9 % lower for one.  Their worst tracked signal is within 1 SD of Winter's mean
# over 52-92 % of the cycle, so `accept: {min_within_sd: 0.4}` on ABLE refuses a chain that ends in a
# non-gait (a 1.90 m, 90 kg subject once reached 0.35 at objective 9.93) without refusing these; its
# retries solve again with corrections, then from Winter's data (a TTA job, warm-started from its guess
# job, reads no `start`: it lists the second retry as a repeat of the first, summary.json skipped_retries).
#
# Run whole again on 2026-12-17 with the TTA conditions started at their guess job's solution with
# IPOPT's warm-start settings (mu_init 1e-6, bound_push = bound_frac = 1e-8; ocp.continuation.
# warm_settings, the default since; the run above had IPOPT's 0.1, 0.01, 0.01): `gaitstudy run
# studies/alignment.yaml --jobs 1`, one core with the other busy, 200 of 200 solved in 9 min 54 s wall,
# job times 593 s in all.  ABLE is unchanged (cold starts; the same optima, median 8.7 s, 740
# iterations); the TTA conditions took a median 1.9 s (0.6-10.6 s, 66 iterations; before 5.7 s, 160)
# and no retry (subject 12 POS1: 41 iterations, 0.944851).  Of the 180 TTA jobs, 94 ended more than
# 1e-4 (relative) lower and 39 higher (at most 0.36 %).  TTA/REF is 1.5-3.8 % lower for 8 of the 20
# subjects, and their prosthetic-side peak hip extension moved by 2-3.8 deg; the largest change is
# subject 2 EXT2, 0.678 -> 0.577.  All ten ANOVAs stay significant.  19 of the 90 post-hoc comparisons
# with TTA/REF changed significance (53 significant, before 44), in hip extension and flexion, hip
# contact forces and Umberger's cost of transport.  Those differences are as large as the spread
# between local optima.  A third start measured it: every TTA condition solved cold from Winter's data
# (`start: {guess: winter, speeds: []}`, no guess jobs; 200 of 200 in 11 min 14 s on two cores, TTA job
# times 1130 s, median 452 iterations).  Taking for each TTA job the lowest of the three optima, 126
# come from this run, 44 from the cold one and 10 from the earlier run.  Against those best-of-three
# optima the post-hoc decisions (50 significant) equal this run's in 87 of 90, the cold run's in 75
# and the earlier run's in 72; all four agree in 69 of 90, and all ten ANOVAs stay significant in each.
# So warm-starting from the guess job is the best single start here.  The 21 decisions that move
# between starts should be confirmed with several starts per job (`multistart`) before a paper reports
# them.
#
# Run whole again on 2026-12-17 with MUMPS's scaling 8 (SolverSettings.mumps_scaling, the default since;
# it changes the pivots, so the path of every solve): `gaitstudy run studies/alignment.yaml --jobs 1`,
# one core with the other busy (so the seconds are inflated), 200 of 200 solved in 11 min 30 s wall,
# job times 689 s; the same iterations (ABLE median 752, the TTA conditions 68).  ABLE ended lower for
# 7 subjects (by up to 2.3 %) and higher for 2 (up to 1.4 %); of the 180 TTA jobs 27 ended lower and 18
# higher (up to 3.7 %).  All ten ANOVAs stay significant; 54 post-hoc comparisons are significant, and
# 86 of 90 decisions equal those of the best-of-three optima above (the run before: 87), 87 of 90 those
# of the run before.
#
# Sign convention (tests/model/test_alignment_sign.py): alignment_flexion_deg > 0 rotates the prosthetic
# shank and foot in the knee-flexion direction (clockwise with the model facing +x), so at a fixed
# posture the prosthetic foot points downward, as a neutral ankle angle at a small plantarflexion
# would (section 4.4); alignment_translation_mm > 0 moves the shank anteriorly.
#
# Primary metabolic outcome: cost_of_transport_umberger_j_per_kg_m (see docs/results-format.md: the
# model of section 4.2.3, "a metabolic energy expenditure model [30]", is a muscle-based model, and
# Umberger's is the one of appendix A implemented in OpenSim, whose Analysis tool chapter IV used).
#
# What the 3D conditions of Table III (internal/external rotation INR/EXR, abduction/adduction ABD/ADD,
# medial/lateral translations MTR/LTR) would need, none of which a planar model has: hip ab/adduction and
# internal/external rotation degrees of freedom (and subtalar/MTP on the intact side), a socket rotation
# about the frontal and transverse axes and a medio-lateral socket offset (a 3D rotation and translation
# of the shank frame at the knee), a 3D contact model with the sideways friction force of eq 4.5 and
# contact points across the foot's width, muscles with 3D paths (moment arms from polynomial fits of
# OpenSim's muscle lengths, eq 4.11), tracking data with frontal and transverse angles and the sideways
# GRF (Lin and Pandy, eq 4.14), and the knee abduction reaction moment of Table IV as an outcome.
name: alignment
description: chapter IV sagittal prosthesis alignment, 20 virtual subjects x 10 conditions
task: gait
options:
  model: {preset: gait2d}
  solver: {preset: default}
  problem:
    nodes: 60
    scheme: backward_euler
    cycle: full
    speed_m_per_s: 1.0
    weights: {tracking: 1.0, effort: 10.0}
  start: {guess: standing, speeds: [0.5]}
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
        options: {accept: {min_within_sd: 0.4}}
      - name: TTA
        options: {model: {prosthesis: {side: right}}}
        guess: ABLE
  - name: alignment
    within: {model: [TTA]}
    levels:
      - name: REF
      - {name: FLE1, options: {model: {prosthesis: {alignment_flexion_deg: 5}}}, guess: REF}
      - {name: FLE2, options: {model: {prosthesis: {alignment_flexion_deg: 10}}}, guess: REF}
      - {name: EXT1, options: {model: {prosthesis: {alignment_flexion_deg: -5}}}, guess: REF}
      - {name: EXT2, options: {model: {prosthesis: {alignment_flexion_deg: -10}}}, guess: REF}
      - {name: ANT1, options: {model: {prosthesis: {alignment_translation_mm: 5}}}, guess: REF}
      - {name: ANT2, options: {model: {prosthesis: {alignment_translation_mm: 20}}}, guess: REF}
      - {name: POS1, options: {model: {prosthesis: {alignment_translation_mm: -5}}}, guess: REF}
      - {name: POS2, options: {model: {prosthesis: {alignment_translation_mm: -20}}}, guess: REF}
reference: TTA/REF
retry:
  - {solver: {max_soc: 4}}
  - {solver: {max_soc: 4}, start: {guess: winter, speeds: []}}
