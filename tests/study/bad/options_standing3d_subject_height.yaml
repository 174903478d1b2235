# a subject whose height sqrt(mass / BMI) is outside 0.5..3 m
# expect-line: 9
# expect-field: options.subject.bmi_kg_per_m2
# expect-text: height
name: s
description: d
task: standing3d
options:
  subject: {mass_kg: 250, bmi_kg_per_m2: 10}  #<
