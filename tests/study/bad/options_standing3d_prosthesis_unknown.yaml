# a prosthesis value that is not none, right or left
# expect-line: 9
# expect-field: options.model.prosthesis
name: s
description: d
task: standing3d
options:
  model:
    prosthesis: both  #<
