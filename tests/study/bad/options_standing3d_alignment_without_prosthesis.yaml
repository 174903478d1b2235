# a knee alignment for the able-bodied model (no prosthesis)
# expect-line: 11
# expect-field: options.model.alignment.flexion_deg
# expect-text: a knee alignment needs a prosthesis
name: s
description: d
task: standing3d
options:
  model:
    prosthesis: none
    alignment: {flexion_deg: 5}  #<
