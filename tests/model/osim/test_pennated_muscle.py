"""Pennated Hill-type muscle (eq 4.6-4.10): hand-computed forces and residuals, the pennation
geometry, AD against central differences, and the equilibrium state."""

import math
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from gaitstudy.model.osim import pennated_muscle as pm
from gaitstudy.model.osim import reader
from gaitstudy.model.osim.gait3d import HAMNER_PATH

HAMNER = Path(HAMNER_PATH)

FISO, LOPT, PHI, SLACK, VMAX, W = 1000.0, 0.1, 0.3, 0.2, 10.0, 0.7
K1 = 0.0022


def one_muscle(**changes):
    values = dict(names=("m",), fiso_n=FISO, lceopt_m=LOPT, pennation_opt_rad=PHI, lslack_see_m=SLACK,
                  vmax_lceopt_per_s=VMAX, width=W, pee_slack=1.0, t_act_s=0.01, t_deact_s=0.04)
    values.update(changes)
    return pm.PennatedMuscleParameters(**values)


def num(x):
    return np.array(ca.DM(x), dtype=float).reshape(-1)


def s_for_fibre_length(l_ce, phi_opt=PHI, lopt=LOPT):
    h = lopt * math.sin(phi_opt)
    return math.sqrt(l_ce ** 2 - h ** 2)


@pytest.fixture(scope="module")
def hamner():
    return pm.PennatedMuscleParameters.from_osim(reader.read_osim(HAMNER).muscles)


# ----------------------------------------------------------------------------- parameters

def test_from_osim_takes_the_file_values(hamner):
    assert hamner.count == 92
    i = hamner.names.index("glut_med1_r")
    assert hamner.fiso_n[i] == 819.0
    assert hamner.lceopt_m[i] == 0.0535
    assert hamner.lslack_see_m[i] == 0.078
    assert hamner.pennation_opt_rad[i] == pytest.approx(0.13962634)
    assert np.all(hamner.vmax_lceopt_per_s == 10.0)
    np.testing.assert_allclose(hamner.width, math.sqrt(0.5))  # W^2 = KshapeActive
    assert np.all(hamner.t_act_s == 0.01) and np.all(hamner.t_deact_s == 0.04)
    assert np.all(hamner.pee_slack == 1.0)
    assert hamner.k_linear_fiso_per_m == 0.0022 and hamner.umax == 0.04
    assert hamner.hill_a == 0.25 and hamner.gmax == 1.5 and hamner.damping_fiso_s_per_lceopt == 0.001


def test_parameters_reject_bad_values():
    with pytest.raises(ValueError, match="fiso_n"):
        one_muscle(fiso_n=-1.0)
    with pytest.raises(ValueError, match="width"):
        one_muscle(names=("a", "b"), width=[0.5, 0.5, 0.5])
    with pytest.raises(ValueError, match="pennation"):
        one_muscle(pennation_opt_rad=2.0)


# ----------------------------------------------------------------------------- geometry

def test_pennation_geometry_constant_thickness():
    p = one_muscle()
    h = LOPT * math.sin(PHI)
    for s in (0.02, 0.0955, 0.15):
        l_ce, cos_phi, phi, _ = (float(v) for v in pm.fiber_geometry(s, 0.0, p))
        assert l_ce * math.sin(phi) == pytest.approx(h, rel=1e-12)
        assert l_ce * math.cos(phi) == pytest.approx(s, rel=1e-12)
        assert cos_phi == pytest.approx(math.cos(phi), rel=1e-12)
        assert l_ce == pytest.approx(math.hypot(s, h), rel=1e-12)
    # optimal fibre length <-> s = l_opt cos(phi_opt), pennation phi_opt there
    l_ce, _, phi, _ = (float(v) for v in pm.fiber_geometry(LOPT * math.cos(PHI), 0.0, p))
    assert l_ce == pytest.approx(LOPT, rel=1e-12) and phi == pytest.approx(PHI, rel=1e-12)
    # shorter fibre -> larger pennation
    assert float(pm.fiber_geometry(0.05, 0.0, p)[2]) > PHI > float(pm.fiber_geometry(0.12, 0.0, p)[2])


def test_fibre_velocity_is_the_chain_rule():
    p = one_muscle()
    s, sdot, dt = 0.09, -0.4, 1e-6
    v = float(pm.fiber_geometry(s, sdot, p)[3])
    l_plus = float(pm.fiber_geometry(s + sdot * dt, 0.0, p)[0])
    l_minus = float(pm.fiber_geometry(s - sdot * dt, 0.0, p)[0])
    assert v == pytest.approx((l_plus - l_minus) / (2 * dt), rel=1e-7)
    assert v == pytest.approx(sdot * float(pm.fiber_geometry(s, 0.0, p)[1]), rel=1e-12)


# ----------------------------------------------------------------------------- forces

def test_residual_at_optimal_length_isometric_full_activation():
    p = one_muscle()
    s = LOPT * math.cos(PHI)
    y = 0.004  # tendon elongation, 2 % strain
    l_m = s + SLACK + y
    f_see = K1 * y + (y / (0.04 * SLACK)) ** 2  # in F_iso: 0.0000088 + 0.25
    st = pm.muscle_state(1.0, s, 0.0, l_m, p)
    assert float(st.f_see_n) == pytest.approx(FISO * f_see, rel=1e-12)
    assert float(st.f_ce_n) == pytest.approx(FISO, rel=1e-12)  # f = g = 1
    assert float(st.f_pee_n) == pytest.approx(0.0, abs=1e-9)  # PEE slack = l_opt
    assert float(st.force_length) == pytest.approx(1.0) and float(st.force_velocity) == pytest.approx(1.0)
    r = float(pm.contraction_residual(1.0, s, 0.0, l_m, p))
    assert r == pytest.approx(f_see - math.cos(PHI), rel=1e-12)


def test_see_force_at_max_strain_and_slack():
    p = one_muscle()
    # F_SEE = F_iso (1 + k1 u_max l_slack) at the strain u_max = 4 % (eq 4.10)
    s = 0.09
    l_m = s + SLACK * 1.04
    assert float(pm.see_force_norm(l_m, s, p)) == pytest.approx(1.0 + K1 * 0.04 * SLACK, rel=1e-12)
    # slack tendon: only the linear k1 term, negative
    assert float(pm.see_force_norm(s + SLACK - 0.01, s, p)) == pytest.approx(-K1 * 0.01, rel=1e-12)


def test_pee_force_reaches_fiso_one_width_beyond_slack():
    p = one_muscle()
    # eq 4.9 with the stretch in l_opt: F_PEE = F_iso (k1 l_opt x + x^2 / W^2), x = l/l_opt - 1
    for x in (0.3, W):
        expected = K1 * LOPT * x + x ** 2 / W ** 2
        st = pm.muscle_state(0.0, s_for_fibre_length(LOPT * (1 + x)), 0.0, 0.5, p)
        assert float(st.f_pee_n) == pytest.approx(FISO * expected, rel=1e-12)
        assert float(st.force_length) == pytest.approx(math.exp(-(x / W) ** 2), rel=1e-12)
    # slack PEE: linear k1 term only
    st = pm.muscle_state(0.0, s_for_fibre_length(0.8 * LOPT), 0.0, 0.5, p)
    assert float(st.f_pee_n) == pytest.approx(FISO * K1 * LOPT * (-0.2), rel=1e-9)


def test_isometric_fibre_force_never_decreases_with_length():
    """With PEE slack = l_opt and k2 = k_PEE/W^2, f(l) + F_PEE(l) is monotone (so eq 4.6 has one
    root); with the planar eq 2.25 stiffness it would not be for W < 1."""
    p = one_muscle(width=0.5)
    lengths = np.linspace(0.5, 2.0, 301) * LOPT
    total = []
    for l_ce in lengths:
        st = pm.muscle_state(1.0, s_for_fibre_length(l_ce), 0.0, 0.5, p)
        total.append(float(st.f_ce_n + st.f_pee_n))
    assert np.all(np.diff(total) > 0)


def test_force_velocity_and_damping():
    p = one_muscle()
    s = LOPT * math.cos(PHI)  # l_CE = l_opt, cos(phi) = cos(PHI)
    # maximal shortening: v = -vmax l_opt/s -> g = 0, only the damping beta v remains
    sdot = -VMAX * LOPT / math.cos(PHI)
    st = pm.muscle_state(1.0, s, sdot, 0.5, p)
    assert float(st.v_ce_m_per_s) == pytest.approx(-VMAX * LOPT, rel=1e-12)
    assert float(st.force_velocity) == pytest.approx(0.0, abs=1e-12)
    assert float(st.f_ce_n) == pytest.approx(FISO * 0.001 * (-VMAX), rel=1e-9)
    # half of vmax shortening: eq 2.21 (vmax + v) / (vmax - v/A) = 5 / 30
    st = pm.muscle_state(0.5, s, 0.5 * sdot, 0.5, p)
    assert float(st.force_velocity) == pytest.approx(5.0 / 30.0, rel=1e-12)
    assert float(st.f_ce_n) == pytest.approx(FISO * (0.5 * 5.0 / 30.0 - 0.001 * 5.0), rel=1e-12)
    # lengthening: (gmax v + c3) / (v + c3), c3 = vmax A (gmax - 1) / (A + 1) = 1
    v = 2.0
    st = pm.muscle_state(1.0, s, v * LOPT / math.cos(PHI), 0.5, p)
    assert float(st.force_velocity) == pytest.approx((1.5 * v + 1.0) / (v + 1.0), rel=1e-12)
    # damping acts at zero activation too (the residual's ds/dt derivative never vanishes)
    st = pm.muscle_state(0.0, s, 0.1, 0.5, p)
    assert float(st.f_ce_n) == pytest.approx(FISO * 0.001 * 0.1 * math.cos(PHI) / LOPT, rel=1e-12)


def test_activation_residual_uses_the_time_constants():
    p = one_muscle(t_act_s=0.01, t_deact_s=0.04)
    assert float(pm.activation_rate(1.0, p)) == pytest.approx(100.0)
    assert float(pm.activation_rate(0.0, p)) == pytest.approx(25.0)
    # full excitation from rest: da/dt = 1/T_act; relaxation from full: da/dt = -1/T_deact
    assert float(pm.activation_residual(0.0, 0.0, 1.0, p)) == pytest.approx(-100.0)
    assert float(pm.activation_residual(0.0, 1.0, 0.0, p)) == pytest.approx(25.0)
    u, a = 0.6, 0.2
    r = 0.6 / 0.01 + 0.4 / 0.04
    assert float(pm.activation_residual(3.0, a, u, p)) == pytest.approx(3.0 - r * (u - a), rel=1e-12)


def test_elementwise_over_muscles_and_symbolic(hamner):
    p = hamner.subset([0, 10, 40])
    s = ca.SX.sym("s", 3)
    r = pm.contraction_residual(0.3, s, 0.0, p.lslack_see_m + p.lceopt_m, p)
    assert r.shape == (3, 1)
    for i in range(3):
        single = p.subset([i])
        value = float(pm.contraction_residual(0.3, 0.05, 0.0, single.lslack_see_m + single.lceopt_m, single))
        assert float(ca.substitute(r[i], s, ca.DM([0.05] * 3))) == pytest.approx(value, rel=1e-12)


# ----------------------------------------------------------------------------- derivatives

@pytest.mark.parametrize("sdot", [-0.3, 0.0, 0.2])
def test_ad_matches_central_differences(hamner, sdot):
    p = hamner.subset([0, 25, 60])
    n = p.count
    a, s, sd, lm = (ca.SX.sym(k, n) for k in ("a", "s", "sd", "lm"))
    x = ca.vertcat(a, s, sd, lm)
    r = pm.contraction_residual(a, s, sd, lm, p)
    f = ca.Function("f", [x], [r])
    jac = ca.Function("j", [x], [ca.jacobian(r, x)])
    rng = np.random.default_rng(3)
    x0 = np.concatenate([rng.uniform(0.1, 0.9, n),
                         p.lceopt_m * rng.uniform(0.7, 1.3, n),
                         np.full(n, sdot) + rng.uniform(-0.01, 0.01, n),
                         p.lslack_see_m * 1.02 + p.lceopt_m])
    j = np.array(jac(x0))
    h = 1e-6
    fd = np.column_stack([(np.array(f(x0 + h * e)) - np.array(f(x0 - h * e))).ravel() / (2 * h)
                          for e in np.eye(4 * n)])
    np.testing.assert_allclose(j, fd, rtol=1e-5, atol=1e-6)
    assert np.all(np.abs(np.diag(j[:, 2 * n:3 * n])) > 0)  # d R / d sdot never zero


# ----------------------------------------------------------------------------- equilibrium

def test_equilibrium_state_hand_case():
    p = one_muscle()
    # at a = 1, l_CE = l_opt: need F_SEE = F_iso cos(phi_opt), i.e. k1 y + y^2/(u_max slack)^2 = cos
    k2 = 1.0 / (0.04 * SLACK) ** 2
    y = (-K1 + math.sqrt(K1 ** 2 + 4 * k2 * math.cos(PHI))) / (2 * k2)
    s_opt = LOPT * math.cos(PHI)
    s = pm.equilibrium_state(1.0, s_opt + SLACK + y, p)
    assert s.shape == (1,)
    assert s[0] == pytest.approx(s_opt, rel=1e-9)


def test_equilibrium_state_satisfies_eq_4_6(hamner):
    rng = np.random.default_rng(7)
    a = rng.uniform(0.0, 1.0, hamner.count)
    n = hamner.count
    lm = hamner.lslack_see_m * rng.uniform(1.0, 1.03, n) + hamner.lceopt_m * rng.uniform(0.6, 1.4, n)
    s = pm.equilibrium_state(a, lm, hamner)
    assert np.all(s > 0) and np.all(s < lm)
    np.testing.assert_allclose(num(pm.contraction_residual(a, s, 0.0, lm, hamner)), 0.0, atol=1e-8)
    # more activation, shorter fibre (longer tendon) at the same muscle-tendon length
    s_more = pm.equilibrium_state(np.minimum(a + 0.1, 1.0), lm, hamner)
    assert np.all(s_more < s)


def test_equilibrium_state_needs_a_stretched_tendon():
    p = one_muscle()
    with pytest.raises(ValueError, match="slack"):
        pm.equilibrium_state(0.5, SLACK * 0.99, p)
