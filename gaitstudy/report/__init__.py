"""Report layer: reduce study results to tables, statistics and figures for a paper.

  results.py     read a study folder (study.json, summary.csv, jobs/*) and trajectory.npz files
  cycles.py      trajectory row layouts, half-cycle unfolding, resampling over the gait cycle
  statistics.py  RM-ANOVA, post-hoc tests, rm-correlation, Pearson, Pareto front
  tables.py      the study tables (DataFrames) and their CSV/Markdown files
  figures.py     gait-cycle figures, stick figures, Pareto front (matplotlib Agg, PNG)
  gait3d_figures.py  chapter IV's 3D gait figures 16-25 (legs, loads, trunk and arms per condition)
  mot.py         OpenSim .mot export of a trajectory
  against.py     two runs of one study compared: jobs in another optimum, decisions that flip
  robustness.py  the family's decisions under each start of a study with starts
  document.py    write_report(study_dir, ...) -> report/report.md

Nothing here imports gaitstudy.model, .ocp, .outcomes or .tasks: the report reads result files.
"""
