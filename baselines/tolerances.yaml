# Tolerances of `gaitstudy check` (gaitstudy/regression/tolerances.py): a value passes when
# |now - baseline| <= abs + rel * |baseline| (abs in the value's unit).  The first family whose
# fnmatch pattern matches the value name wins, so the order matters (gain_p_nm_per_rad is a gain,
# not a moment; deviation_rad2_s an objective term, not a duration).  Every stored baseline value
# has a family with a unit below; none falls to the catch-all 'other' (tests/regression/
# test_tolerance_guard.py checks this, and that each family passes its `spread` and fails `matters`).
#
# spread: the largest difference measured between machines and runs (tools/regression_spread.sh,
#   2026-12-23, studies/regression/ at the coarse gait tol 1e-3, against the stored baselines, which
#   this machine reproduces bit for bit with its defaults).  Settings: OPENBLAS_CORETYPE Prescott,
#   Nehalem, Sandybridge (the kernels NumPy's and SciPy's OpenBLAS pick; CasADi's OpenBLAS, used by
#   IPOPT/MUMPS, is a fixed CORE2 build and ignores it; SkylakeX needs AVX-512, absent here), one BLAS
#   thread instead of two, glibc's libm and NumPy's loops without AVX2/FMA (GLIBC_TUNABLES,
#   NPY_DISABLE_CPU_FEATURES), and the jobs run serially with one built NLP per worker.  Threads and
#   job order: every value bit for bit equal.  Processor kernels: the spreads below, all within the
#   coarse solver's tol.  Where an earlier measurement was larger (perturbed starts that reach the same
#   optimum, Dec 2026; a machine with another processor, issue 31) that figure is kept.
# matters: the smallest change that must fail.  A real change, Fmax of the right soleus +5 %
#   (gait_able_tta, ABLE), moved joint moments by up to 2.0 % (0.6 N m), muscle forces 2.8 % (30 N),
#   joint angles 0.6 % (0.07 deg), the objective 0.6 %, metabolic rates 0.13 %, the asymmetry of the
#   symmetric able-bodied gait from 1e-14 to 0.016 N^2 m^2 s (0.12 N m RMS); pendulum mass +5 %: the
#   swing-up objective 10 %, gains x 37; reaching force-length width +5 %: caught
#   (tests/regression/test_check.py).  `matters` sits below those effects, the tolerance between.
version: 1
families:
  # inputs echoed as outcomes: exact
  - name: subject
    patterns: [mass_kg, height_m, speed_m_per_s]
    rel: 1.0e-8
    abs: 0.0
    spread: {rel: 0.0, abs: 0.0}
    matters: {rel: 1.0e-6, abs: 1.0e-6}
  # fraction of collocation points within 1 SD of Winter's data: spread 0 measured; one point of the
  # coarsest regression grid (12 per half cycle, 0.083) may flip; two points matter
  - name: fit
    patterns: ["within_sd_*"]
    rel: 1.0e-8
    abs: 0.09
    spread: {rel: 0.0, abs: 0.084}
    matters: {rel: 0.0, abs: 0.166}
  # feedback gains (pendulums, N m/rad, N m s/rad, 1/rad, s/rad): spread 0 (the start is fixed in the
  # spec; a perturbed start ends in another optimum, 50-150 % away, which is meant to fail)
  - name: gains
    patterns: ["gain_*"]
    rel: 1.0e-3
    abs: 1.0e-3
    spread: {rel: 0.0, abs: 0.0}
    matters: {rel: 1.0e-2, abs: 1.0e-2}
  # eq 3.3 moment asymmetry as an RMS (N m): zero by symmetry for able-bodied and torque-driven gaits,
  # where it is rounding noise magnified by the square root (1e-9 to 2e-5 N m here, 9.5e-5 on another
  # machine); so an absolute floor of hundredths of a newton-metre
  - name: asymmetry_rms
    patterns: [asymmetry_rms_nm]
    rel: 1.0e-3
    abs: 1.0e-2
    spread: {rel: 6.6e-5, abs: 1.0e-4}
    matters: {rel: 1.0e-2, abs: 1.0e-1}
  # eq 3.3 J2 itself (N^2 m^2 s), T x RMS^2: the same floor squared over a 1.1 s cycle
  - name: asymmetry
    patterns: [asymmetry_n2m2s]
    rel: 1.0e-3
    abs: 1.0e-4
    spread: {rel: 6.6e-5, abs: 1.0e-8}
    matters: {rel: 1.0e-2, abs: 1.0e-2}
  # objective and its unweighted terms (dimensionless or the term's own unit, O(1e-3..1e3))
  - name: objective
    patterns: [objective, "term_*", "effort_*", "deviation_*"]
    rel: 1.0e-3
    abs: 1.0e-6
    spread: {rel: 6.6e-5, abs: 1.0e-7}
    matters: {rel: 5.0e-3, abs: 1.0e-5}
  # metabolic rate (W/kg) and cost of transport (J/kg/m)
  - name: metabolic
    patterns: ["metabolic_*", "cost_of_transport_*"]
    rel: 8.0e-4
    abs: 1.0e-4
    spread: {rel: 2.5e-4, abs: 1.0e-5}
    matters: {rel: 1.3e-3, abs: 2.0e-3}
  # muscle power and work per body mass (W/kg, J/kg)
  - name: power
    patterns: ["*_w_per_kg", "*_j_per_kg"]
    rel: 1.0e-3
    abs: 1.0e-3
    spread: {rel: 1.1e-4, abs: 1.8e-4}
    matters: {rel: 5.0e-3, abs: 5.0e-3}
  # max scaled dynamics residual (~1e-10): anything below 1e-6 is a converged solve
  - name: residuals
    patterns: [dynamics_residual_max]
    rel: 1.0e-8
    abs: 1.0e-6
    spread: {rel: 0.0, abs: 1.3e-13}
    matters: {rel: 0.0, abs: 1.0e-5}
  # co-contraction and other percentages (%)
  - name: percent
    patterns: ["*_pct"]
    rel: 1.0e-3
    abs: 1.0e-2
    spread: {rel: 1.1e-4, abs: 2.7e-3}
    matters: {rel: 5.0e-3, abs: 0.1}
  # activations, excitations, co-contraction indices, fractions of time (fractions of 1)
  - name: activations
    patterns: ["activation_*", "excitation_*", "u0_*", input_min, "cocontraction_*", rate_sign_fraction,
               gain_at_bound, "stance_fraction_*"]
    rel: 1.0e-3
    abs: 1.0e-4
    spread: {rel: 1.0e-4, abs: 1.0e-5}
    matters: {rel: 5.0e-3, abs: 1.0e-3}
  # joint moments per body mass and per body mass and height (N m/kg, N m/kg/m): the moments' floor
  # 0.02 N m over 75 kg
  - name: moments_per_mass
    patterns: ["*_nm_per_kg", "*_nm_per_kg_m"]
    rel: 1.5e-3
    abs: 2.5e-4
    spread: {rel: 1.9e-4, abs: 1.0e-4}
    matters: {rel: 5.0e-3, abs: 1.5e-3}
  # intersegmental joint forces per body mass (N/kg; the 3D model's hip and knee): the GRF floor, 1e-3
  # BW = 9.8e-3 N/kg, and its relative tolerance.  Spread: regression/gait3d (warm from the shipped 3D
  # solution) under the settings above, 2026-12-24: every value of the study bit for bit equal
  - name: forces_per_mass
    patterns: ["*_n_per_kg"]
    rel: 1.5e-3
    abs: 1.0e-2
    spread: {rel: 0.0, abs: 0.0}
    matters: {rel: 5.0e-3, abs: 5.0e-2}
  # joint angles (deg)
  - name: angles
    patterns: ["*_deg"]
    rel: 1.5e-3
    abs: 1.0e-2
    spread: {rel: 4.3e-4, abs: 2.8e-3}
    matters: {rel: 5.0e-3, abs: 5.0e-2}
  # joint angles (rad): the same floor, 0.01 deg = 1.75e-4 rad
  - name: angles_rad
    patterns: ["*_rad"]
    rel: 1.5e-3
    abs: 1.75e-4
    spread: {rel: 4.3e-4, abs: 5.0e-5}
    matters: {rel: 5.0e-3, abs: 8.7e-4}
  # angular velocities and eigenvalues (rad/s, 1/s)
  - name: rates
    patterns: ["*_per_s"]
    rel: 1.0e-3
    abs: 1.0e-3
    spread: {rel: 4.3e-6, abs: 3.5e-5}
    matters: {rel: 5.0e-3, abs: 5.0e-3}
  # cadence (steps/min)
  - name: cadence
    patterns: ["*_steps_per_min"]
    rel: 5.0e-4
    abs: 1.0e-2
    spread: {rel: 2.0e-6, abs: 2.0e-4}
    matters: {rel: 2.0e-3, abs: 0.1}
  # joint moments and torques (N m, N^2 m^2 for squared ones)
  - name: moments
    patterns: ["*_nm", "*_nm2"]
    rel: 1.5e-3
    abs: 2.0e-2
    spread: {rel: 1.9e-4, abs: 7.3e-3}
    matters: {rel: 5.0e-3, abs: 0.1}
  # GRFs and joint contact forces (BW)
  - name: forces_bw
    patterns: ["grf_*", "peak_jcf_*", "*_bw"]
    rel: 1.5e-3
    abs: 1.0e-3
    spread: {rel: 2.9e-4, abs: 9.2e-5}
    matters: {rel: 5.0e-3, abs: 5.0e-3}
  # muscle and tendon forces (N)
  - name: muscle_forces
    patterns: ["muscle_force_*", "*_n"]
    rel: 1.5e-3
    abs: 0.5
    spread: {rel: 2.9e-4, abs: 0.08}
    matters: {rel: 5.0e-3, abs: 2.0}
  # lengths (m): step length
  - name: lengths
    patterns: ["*_m"]
    rel: 1.0e-3
    abs: 1.0e-4
    spread: {rel: 1.0e-4, abs: 1.0e-5}
    matters: {rel: 5.0e-3, abs: 1.0e-3}
  # durations and times (s): swing-up time crossing 0
  - name: durations
    patterns: ["*_s"]
    rel: 5.0e-4
    abs: 1.0e-4
    spread: {rel: 5.5e-6, abs: 6.0e-6}
    matters: {rel: 2.0e-3, abs: 1.0e-3}
  # anything else: strict (no stored baseline value falls here; a new outcome without a family does)
  - name: other
    patterns: ["*"]
    rel: 1.0e-3
    abs: 1.0e-6
