# a knee abduction beyond the +-20 deg bound, in a level
# expect-line: 13
# expect-field: options.model.alignment.abduction_deg
# expect-text: less than or equal to 20
name: s
description: d
task: standing3d
options: {model: {prosthesis: right}}
factors:
  - name: alignment
    levels:
      - {name: REF}
      - {name: ABD3, options: {model: {alignment: {abduction_deg: 25}}}, guess: REF}  #<
