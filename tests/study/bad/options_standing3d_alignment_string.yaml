# a string where a translation (mm) belongs
# expect-line: 12
# expect-field: options.model.alignment.lateral_mm
# expect-text: expected a number, got a string ('5 mm')
name: s
description: d
task: standing3d
options:
  model:
    prosthesis: right
    alignment:
      lateral_mm: 5 mm  #<
