# an alignment that does not exist (twist), in a level
# expect-line: 13
# expect-field: options.model.alignment.twist_deg
# expect-text: unknown field; allowed: abduction_deg, anterior_mm, flexion_deg, lateral_mm, rotation_deg
name: s
description: d
task: standing3d
options: {model: {prosthesis: right}}
factors:
  - name: alignment
    levels:
      - {name: REF}
      - {name: TWI1, options: {model: {alignment: {twist_deg: 5}}}, guess: REF}  #<
