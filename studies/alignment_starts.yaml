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
