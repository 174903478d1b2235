# negative mass distribution
# expect-line: 11
# expect-field: subjects.mass_kg.mean
# expect-text: Input should be greater than 10
name: g
description: d
task: gait
options: {problem: {nodes: 24}}
subjects: 
  count: 2
  mass_kg: {mean: -75, sd: 10}  #<
factors:
  - name: model
    levels:
      - name: ABLE
      - name: TTA
        options: {model: {prosthesis: {side: right}}}
        guess: ABLE
