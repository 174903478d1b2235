"""Soleus verification (section 5.2.2 / figure 26) and totals (eq 5.1)."""

import numpy as np
import pytest

from gaitstudy.metabolics import (RESTING_RATE_W_PER_KG, average_rate, cost_of_transport,
                                  cycle_integral, gait_model_properties, joint_group_weights,
                                  soleus_table, summarize)

OTHERS = ("umberger", "bhargava", "houdijk", "lichtwark", "minetti")


def pivot(table):
    return table.pivot_table(index=["velocity_lceopt_per_s", "activation"], columns="model",
                             values="edot_w_per_kg")


@pytest.fixture(scope="module")
def table():
    return pivot(soleus_table())


def test_table_layout():
    t = soleus_table()
    assert len(t) == 6 * 5 * 3
    assert set(t.model) == {"margaria", *OTHERS}
    assert sorted(t.activation.unique()) == [0.05, 0.25, 0.5, 0.75, 1.0]
    assert sorted(t.velocity_lceopt_per_s.unique()) == [-1.0, 0.0, 1.0]
    # F_ce = a f_l g(v) Fmax: g(-1) = 9/14, g(0) = 1, g(+1) = 1.25 (c3 = 1)
    row = t[(t.model == "margaria") & (t.activation == 0.5)].set_index("velocity_lceopt_per_s")
    np.testing.assert_allclose(row.fce_n.loc[[-1.0, 0.0, 1.0]],
                               [0.5 * 4000 * 9 / 14, 2000.0, 0.5 * 4000 * 1.25], rtol=1e-12)


def test_margaria_zero_when_isometric(table):
    np.testing.assert_array_equal(table.loc[0.0]["margaria"].values, 0.0)
    assert np.all(table.loc[0.0][list(OTHERS)].values > 0)


def test_only_margaria_and_minetti_positive_when_lengthening(table):
    length = table.loc[1.0]
    assert np.all(length[["margaria", "minetti"]].values > 0)
    assert np.all(length[["umberger", "bhargava", "houdijk", "lichtwark"]].values < 0)


def test_only_margaria_and_minetti_positive_with_2003_lengthening_coefficient():
    t = pivot(soleus_table(options={"umberger": {"lengthening": "2003"}}))
    assert np.all(t.loc[1.0]["umberger"].values < 0)


def test_margaria_shortening_more_than_twice_others(table):
    short = table.loc[-1.0]
    marg = short["margaria"].values
    # Holds exactly for these models with the appendix equations:
    for model in ("umberger", "houdijk", "minetti"):
        assert np.all(marg > 2 * short[model].values), model
    # With eq 10 (t_stim = 1 s, gamma = 0.56) Lichtwark is below half of Margaria too
    # (2.07x); with the smooth-form gamma = 1.5 it would be only 1.4x.  Bhargava: 1.83x.
    assert np.all(marg > 2 * short["lichtwark"].values)
    assert np.all(marg > 1.8 * short["bhargava"].values)
    assert np.all(marg > short[list(OTHERS)].max(axis=1).values)


def minetti_largest_isometric(t_stim):
    iso = pivot(soleus_table(t_stim=t_stim)).loc[0.0]
    return bool(np.all(iso["minetti"].values >= iso[list(OTHERS)].max(axis=1).values))


def test_originals_use_their_stimulation_time_constants():
    t = soleus_table()
    stim = t[t.model.isin(["bhargava", "lichtwark"])]
    np.testing.assert_array_equal(stim.t_stim_s, 1.0)
    assert t[~t.model.isin(["bhargava", "lichtwark"])].t_stim_s.isna().all()
    assert soleus_table(smooth=True).t_stim_s.isna().all()
    # eq 10 at 1 s: gamma = 0.561 instead of the smooth form's 1.5
    lw = pivot(t)["lichtwark"]
    lw_smooth = pivot(soleus_table(options={"lichtwark": {"t_stim": None}}))["lichtwark"]
    assert np.all(lw.loc[0.0].values < lw_smooth.loc[0.0].values)


def test_minetti_largest_when_isometric_from_half_a_second_of_stimulation():
    """Figure 26: Minetti has the largest isometric rate; with eq 10 and 17 from 0.492 s on
    (below, Bhargava's phi at a = 0.05 grows beyond it)."""
    assert minetti_largest_isometric(1.0) and minetti_largest_isometric(0.5)
    assert not minetti_largest_isometric(0.45)


def test_smooth_table_is_nonnegative_and_close_when_shortening():
    orig = pivot(soleus_table(options={m: {"t_stim": None} for m in ("bhargava", "lichtwark")}))
    sm = pivot(soleus_table(smooth=True, epsilon=1e-4))
    assert np.all(sm.values > 0)
    np.testing.assert_allclose(sm.loc[-1.0][["houdijk", "lichtwark", "minetti", "margaria"]],
                               orig.loc[-1.0][["houdijk", "lichtwark", "minetti", "margaria"]],
                               rtol=1e-5)


# ------------------------------------------------------------------ totals
def test_rectangle_and_trapezoid_integrals():
    dt = 0.01
    rates = np.column_stack([np.full(100, 50.0), np.arange(100.0)])
    e, T = cycle_integral(rates, dt=dt)
    np.testing.assert_allclose(e, [50.0 * 100 * dt, dt * 99 * 100 / 2], rtol=1e-12)
    assert T == pytest.approx(1.0)
    t = np.arange(100) * dt
    e2, T2 = cycle_integral(rates, t=t, method="trapezoid")
    np.testing.assert_allclose(e2, [50.0 * 0.99, 0.5 * 99 * 0.99], rtol=1e-12)
    assert T2 == pytest.approx(0.99)
    np.testing.assert_allclose(cycle_integral(rates, t=t)[0], e, rtol=1e-12)
    with pytest.raises(ValueError):
        cycle_integral(rates, t=t ** 2)


def test_rate_cost_of_transport_and_basal():
    rates = np.full((50, 2), [120.0, 30.0])     # W
    mass, speed = 75.0, 1.25
    r = average_rate(rates, mass, dt=0.02)
    assert r == pytest.approx(150.0 / 75.0)
    assert cost_of_transport(rates, mass, speed, dt=0.02) == pytest.approx(2.0 / 1.25)
    rb = average_rate(rates, mass, dt=0.02, include_basal=True)
    assert rb == pytest.approx(2.0 + RESTING_RATE_W_PER_KG)
    assert RESTING_RATE_W_PER_KG == 1.13
    s = summarize(rates, mass, dt=0.02, speed=speed, names=["a", "b"])
    np.testing.assert_allclose(s.per_unit, [1.6, 0.4])
    np.testing.assert_allclose(s.per_unit_cost_of_transport, [1.28, 0.32])
    assert s.groups == {}
    assert len(s.to_frame()) == 4


def test_joint_groups_split_biarticular_by_moment_arm():
    props = gait_model_properties(both_legs=True)
    w = joint_group_weights(props.names)
    total = w["hip"] + w["knee"] + w["ankle"]
    np.testing.assert_allclose(total, 1.0)
    i = props.names.index("hamstrings_l")
    assert w["hip"][i] == pytest.approx(7.2 / 10.6)
    assert w["knee"][i] == pytest.approx(3.4 / 10.6)
    j = props.names.index("gastrocnemius_r")
    assert w["ankle"][j] == pytest.approx(5.3 / 7.3)
    rates = np.ones((10, 16)) * 75.0
    s = summarize(rates, 75.0, dt=0.1, names=props.names, speed=1.0)
    assert sum(s.groups.values()) == pytest.approx(s.total)
    assert s.groups["hip"] == pytest.approx(2 * (1 + 1 + 7.2 / 10.6 + 3.4 / 8.4))


def test_the_casadi_free_model_names_are_the_models_in_their_order():
    from gaitstudy import metabolic_names, metabolics

    assert metabolic_names.MUSCLE_MODELS == tuple(metabolics.original.MODELS)
    assert metabolic_names.MODELS == metabolic_names.MUSCLE_MODELS + ("kim",)
