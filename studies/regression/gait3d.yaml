# regression/gait3d: predictive 3D gait (chapter IV's model, task gait3d) at its coarsest: a full cycle
# on 8 collocation points at 1 m/s with eq 4.14's weights, from the shipped 3D solution
# (gaitstudy/data/reference_gait3d.npz, solved at eq 4.4-4.5's friction velocity v0 = 0.1 m/s) one
# friction step down to v0 = 0.03 m/s at IPOPT tol 1e-3; then the transtibial prosthesis (REF) warm
# from it.  Not from the reference data: that cold solve's path differs between machines (265-291
# iterations, objectives 0.842-0.845, and once 3000 iterations without converging, under other BLAS
# kernels and libm variants), a warm one does not.  The point blocks run in CasADi's virtual machine,
# so CI does not spend gcc's first compile of the 3D blocks (about 8 min per model).
name: gait3d
description: regression, 3D gait (ABLE and TTA/REF), 8 points, smoothed contact
task: gait3d
options:
  model: {friction_velocity_m_per_s: 0.03}
  problem: {nodes: 8, speed_m_per_s: 1.0}
  start: {guess: reference, friction_velocities_m_per_s: []}
  solver: {tol: 1.0e-3, compile: false}
factors:
  - name: model
    levels:
      - name: ABLE
      - name: TTA
        options: {model: {prosthesis: right}}
        guess: ABLE
