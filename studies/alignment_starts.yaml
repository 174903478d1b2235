# alignment_starts: studies/alignment.yaml (chapter IV, 20 virtual subjects x 10 sagittal conditions;
# its header gives the design and the measurements behind it) with every job solved from three
# starts, so the report says which findings hold whatever local optimum a start finds (its robustness
# section; Table IV marks with a dagger a decision that not every start shares):
#   warm        ABLE from standing (its own start); every TTA condition from its guess job's solution
#               with IPOPT's warm-start settings (mu_init 1e-6, bound_push = bound_frac = 1e-8)
#   winter      every job cold from Winter's data (no guess job, no speed steps)
#   warm_ipopt  as warm, with IPOPT's own barrier start (mu_init 0.1, bound_push = bound_frac = 0.01),
#               also on the fine stage after ABLE's coarse mesh
# The best success of the three is each job's result, and the guess of the dependants.
#
# Run whole on 2026-12-23 (`gaitstudy run studies/alignment_starts.yaml --jobs 2`, 2 cores): 200 of 200
# solved in 29 min 25 s wall (the single-start study: 9 min 54 s to 12 min 55 s, so 2.3-3.0 x); 600
# solves, 2 failed (warm_ipopt: one ABLE, one TTA job), job times 3502 s.  TTA starts, median: warm 1.9 s
# (68 iterations), winter 6.0 s (448), warm_ipopt 5.5 s (165).  The best optimum came from warm in 129
# jobs, winter in 50, warm_ipopt in 21.  `gaitstudy report`: all ten ANOVAs significant on the best
# optima, 8 of them under every start (the left knee contact force and the asymmetry are not under
# warm_ipopt, whose failed jobs also drop two subjects from its tests); 52 of 90 post-hoc decisions
# significant, 30 of those under every start; 70 of the 100 decisions robust.  Between-start spread of
# a job's outcome: median 0.10-0.30 deg in the peak hip angles, at most 4-8 deg, against the largest
# post-hoc difference of 1.7-3.4 deg.  Robust against REF in FLE1, FLE2, EXT1 and EXT2: the prosthetic
# side's hip contact force (-0.54, -0.81, +0.35, +0.60 BW) and knee contact force (+0.12, +0.24, -0.18,
# -0.25 BW), Umberger's cost of transport in EXT1 and EXT2 (+0.06, +0.16 J/kg/m), and the intact side's
# peak hip flexion and extension in FLE2 only (FLE1, EXT1, EXT2 move with the start).
name: alignment_starts
description: chapter IV sagittal prosthesis alignment, 20 virtual subjects x 10 conditions, three starts per job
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
starts:
  - {name: warm}
  - {name: winter, cold: true, options: {start: {guess: winter, speeds: []}}}
  - {name: warm_ipopt, options: {solver: {mu_init: 0.1, bound_push: 0.01, bound_frac: 0.01}}}
