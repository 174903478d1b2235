# IPOPT as measured best on the 60-node gait problem (see gaitstudy.ocp.problem.SolverSettings).
hessian: exact
tol: 1.0e-8
constraint_tol: 1.0e-4
max_iter: 3000
mumps_pivot_order: 5
mumps_permuting_scaling: 0
mumps_scaling: 8
perturb_always_cd: true
max_soc: 0
