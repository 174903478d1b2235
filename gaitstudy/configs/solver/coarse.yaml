# Looser tolerances for quick regression runs (CI smoke study); not for results in a paper.
hessian: exact
tol: 1.0e-3
constraint_tol: 1.0e-3
max_iter: 1500
mumps_pivot_order: 5
mumps_permuting_scaling: 0
mumps_scaling: 8
perturb_always_cd: true
max_soc: 0
