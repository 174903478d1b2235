"""Polynomial muscle-length fits (gaitstudy.model.osim.path_fits) of the Hamner 2010 model: the
criteria on fresh states, the fitted moment arms against OpenSim 4.6 (fixture), the CasADi form
against numpy, and the JSON cache. All 92 muscles are fitted once for the module (~10 s)."""

import json
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from gaitstudy.model.osim import kinematics as kin
from gaitstudy.model.osim import path_fits as pf
from gaitstudy.model.osim import paths
from gaitstudy.model.osim.reader import read_osim
from gaitstudy.model.osim.gait3d import HAMNER_PATH
from opensim_fixture import FIXTURE

HAMNER = Path(HAMNER_PATH)

pytestmark = pytest.mark.skipif(not HAMNER.is_file() or not FIXTURE.is_file(),
                                reason="Hamner 2010 model or OpenSim fixture missing")

# the muscles whose path jumps by ~3 cm where a ConditionalPathPoint switches (hip flexion 45 and
# -90 deg, inside the file's +-120 deg range): no polynomial can meet 3 mm RMS over that range
DISCONTINUOUS = {"iliacus_r", "psoas_r", "iliacus_l", "psoas_l"}
FRESH_STATES = 3000
CHEAP = pf.FitSettings(max_order=3, min_samples=300, max_samples=300, check_samples=300, rms_moment_arm_m=None)


@pytest.fixture(scope="module")
def model():
    return read_osim(HAMNER)


@pytest.fixture(scope="module")
def fits(model):
    return pf.fit_paths(model)


@pytest.fixture(scope="module")
def reference(model):
    data = np.load(FIXTURE, allow_pickle=False)
    assert tuple(data["coordinate_names"]) == kin.coordinate_names(model)
    return {key: data[key] for key in ("q", "muscle_length", "moment_arm")}


@pytest.fixture(scope="module")
def fresh(model, fits):
    """States uniform in the fit ranges from a seed the fitting did not use: the true lengths, and
    per muscle the fits' length RMS and largest per-coordinate moment-arm RMS there."""
    rng = np.random.default_rng(424242)
    q = np.tile([c.default for c in model.coordinates()], (FRESH_STATES, 1)).astype(float)
    index = {n: i for i, n in enumerate(kin.coordinate_names(model))}
    for name, low, high in fits.ranges:
        q[:, index[name]] = rng.uniform(low, high, FRESH_STATES)
    lengths, arms = paths.lengths_and_moment_arms(model, q)
    length_rms, arm_rms, _ = _per_muscle_errors(fits, q, lengths, arms)
    return lengths, length_rms, arm_rms


def _per_muscle_errors(fits, q, lengths, arms):
    """Length RMS (M), largest per-coordinate moment-arm RMS (M) and largest moment-arm error (M),
    fitted minus true."""
    fitted_l, fitted_r = pf.fitted_lengths_and_moment_arms(fits, q)
    length_rms = np.sqrt(np.mean((fitted_l - lengths) ** 2, axis=0))
    arm_rms = np.sqrt(np.mean((fitted_r - arms) ** 2, axis=0)).max(axis=1)
    return length_rms, arm_rms, np.abs(fitted_r - arms).max(axis=(0, 2))


def test_fits_cover_every_muscle_and_its_spanned_coordinates(model, fits):
    assert fits.muscle_names() == tuple(m.name for m in model.muscles)
    for muscle, fit in zip(model.muscles, fits.fits):
        assert fit.coordinates == paths.spanned_coordinates(model, muscle)
        assert 1 <= fit.order <= 9
        assert fit.exponents == pf.monomial_exponents(len(fit.coordinates), fit.order)
    # the fit ranges are the file's ranges (subtalar and mtp included; no muscle spans an arm joint)
    file_ranges = {c.name: c.range for c in model.coordinates()}
    assert {name for name, _, _ in fits.ranges} >= {"subtalar_angle_r", "mtp_angle_l"}
    assert not any(name.startswith(("arm_", "elbow_", "pro_sup", "wrist")) for name, _, _ in fits.ranges)
    for name, low, high in fits.ranges:
        assert (low, high) == file_ranges[name]


def test_length_criteria_on_fresh_states(fits, fresh):
    """Both length criteria (RMS < 5 % of min(range, mean length) and < 3 mm) hold on fresh states
    for every muscle but the four whose path jumps at a conditional point; those are flagged."""
    lengths, length_rms, _ = fresh
    scale = np.minimum(lengths.max(axis=0) - lengths.min(axis=0), lengths.mean(axis=0))
    ok = (length_rms < 0.05 * scale) & (length_rms < 3e-3)
    failing = {f.muscle for f, good in zip(fits.fits, ok) if not good}
    assert failing == DISCONTINUOUS
    assert {f.muscle for f in fits.fits if not f.meets_length_criteria} == DISCONTINUOUS
    assert {f.muscle for f in fits.fits if f.conditional_jump_m > 3e-3} == DISCONTINUOUS
    assert np.max(length_rms[[f.muscle in DISCONTINUOUS for f in fits.fits]]) < 9e-3


def test_stored_errors_agree_with_fresh_states(fits, fresh):
    """The held-out errors stored with each fit are what fresh states show (sampling noise aside),
    and the muscles said to meet the moment-arm criterion (3 mm) meet it on fresh states too."""
    _, length_rms, arm_rms = fresh
    stored_l = np.array([f.rms_length_m for f in fits.fits])
    stored_r = np.array([f.rms_moment_arm_m for f in fits.fits])
    assert np.all(length_rms < 1.25 * stored_l + 2e-4), np.max(length_rms / stored_l)
    assert np.all(arm_rms < 1.4 * stored_r + 5e-4), np.max(arm_rms / stored_r)
    passing = np.array([f.meets_moment_arm_criterion for f in fits.fits])
    assert passing.sum() >= 45
    assert np.all(arm_rms[passing] < 3.5e-3), np.max(arm_rms[passing])


def test_fitted_moment_arms_against_opensim(fits, reference, capsys):
    """Fitted lengths and moment arms -dl/dq against OpenSim at the fixture states (all inside the fit
    ranges). Bounds: length RMS < 3 mm (< 9 mm for the four discontinuous muscles); moment-arm RMS
    (largest per coordinate) < 4 mm for the muscles meeting the moment-arm criterion and < 12 mm
    for all, each within 1.5 x its held-out RMS + 1 mm."""
    q = reference["q"]
    ranges = {name: (low, high) for name, low, high in fits.ranges}
    index = {n: i for i, n in enumerate(fits.model_coordinates)}
    inside = np.all([(q[:, index[n]] >= lo) & (q[:, index[n]] <= hi) for n, (lo, hi) in ranges.items()], axis=0)
    assert inside.all()
    length_rms, arm_rms, arm_max = _per_muscle_errors(fits, q, reference["muscle_length"], reference["moment_arm"])
    smooth = np.array([f.muscle not in DISCONTINUOUS for f in fits.fits])
    passing = np.array([f.meets_moment_arm_criterion for f in fits.fits])
    stored_r = np.array([f.rms_moment_arm_m for f in fits.fits])
    with capsys.disabled():
        print(f"\npath fits vs OpenSim (200 states): length RMS max {1e3 * length_rms[smooth].max():.2f} mm "
              f"(discontinuous {1e3 * length_rms[~smooth].max():.2f} mm); moment-arm RMS max "
              f"{1e3 * arm_rms[passing].max():.2f} mm (criterion met), {1e3 * arm_rms.max():.2f} mm (all); "
              f"moment-arm max error {1e3 * arm_max.max():.1f} mm")
    assert np.all(length_rms[smooth] < 3e-3)
    assert np.all(length_rms < 9e-3)
    assert np.all(arm_rms[passing] < 4e-3)
    assert np.all(arm_rms < 12e-3)
    assert np.all(arm_rms < 1.5 * stored_r + 1e-3)


def test_casadi_equals_numpy(fits, reference):
    q = reference["q"][:50]
    lengths, arms = pf.fitted_lengths_and_moment_arms(fits, q)
    q_sx = ca.SX.sym("q", len(fits.model_coordinates))
    l_sx, r_sx = pf.length_and_moment_arms(fits, q_sx)
    assert isinstance(l_sx, ca.SX) and l_sx.shape == (92, 1) and r_sx.shape == (92, 37)
    function = ca.Function("f", [q_sx], [l_sx, r_sx])
    for i in range(q.shape[0]):
        l_i, r_i = function(q[i])
        np.testing.assert_allclose(np.array(l_i).ravel(), lengths[i], rtol=0, atol=1e-12)
        np.testing.assert_allclose(np.array(ca.densify(r_i)), arms[i], rtol=0, atol=1e-11)
    # the moment arms are -dl/dq: the same as AD of the fitted lengths
    jac = ca.Function("j", [q_sx], [-ca.jacobian(l_sx, q_sx)])
    np.testing.assert_allclose(np.array(jac(q[0])), arms[0], rtol=0, atol=1e-11)
    # MX in, MX out; numbers in, DM out
    l_mx, _ = pf.length_and_moment_arms(fits, ca.MX.sym("q", 37))
    assert isinstance(l_mx, ca.MX)
    l_dm, _ = pf.length_and_moment_arms(fits, q[1])
    np.testing.assert_allclose(np.array(l_dm).ravel(), lengths[1], rtol=0, atol=1e-12)


def test_casadi_on_a_reduced_coordinate_list(fits, reference):
    """q of a reduced model (subtalar and mtp fixed) with the fixed values passed separately."""
    fixed = {"subtalar_angle_r": 0.1, "mtp_angle_r": -0.2, "subtalar_angle_l": 0.0, "mtp_angle_l": 0.3}
    names = tuple(n for n in fits.model_coordinates if n not in fixed)
    full = reference["q"][3].copy()
    for n, v in fixed.items():
        full[fits.model_coordinates.index(n)] = v
    lengths, arms = pf.fitted_lengths_and_moment_arms(fits, full[None])
    keep = [fits.model_coordinates.index(n) for n in names]
    l_dm, r_dm = pf.length_and_moment_arms(fits, full[keep], names, fixed)
    np.testing.assert_allclose(np.array(l_dm).ravel(), lengths[0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.array(ca.densify(r_dm)), arms[0][:, keep], rtol=0, atol=1e-11)
    with pytest.raises(ValueError, match="neither in q nor fixed"):
        pf.length_and_moment_arms(fits, full[keep], names)


def test_fit_report(fits):
    report = pf.fit_report(fits)
    lines = report.splitlines()
    assert any(line.startswith("soleus_r ") for line in lines)
    assert "length criteria not met (4)" in report
    assert len([line for line in lines if line.split() and line.split()[0] in fits.muscle_names()]) == 92


def test_json_round_trip(fits):
    again = pf.fits_from_json(pf.fits_to_json(fits))
    assert again == fits


def test_damaged_json_is_rejected(fits):
    data = json.loads(pf.fits_to_json(fits))
    data["fits"][0]["coefficients"] = data["fits"][0]["coefficients"][:-1]
    with pytest.raises(ValueError):
        pf.fits_from_json(json.dumps(data))
    with pytest.raises(ValueError):
        pf.fits_from_json(pf.fits_to_json(fits)[:-100])


def test_cache_round_trip_and_refit(tmp_path, monkeypatch):
    monkeypatch.setenv("GAITSTUDY_CACHE", str(tmp_path))
    first = pf.load_or_fit(HAMNER, CHEAP)
    target = pf.cache_path(HAMNER, CHEAP)
    assert target.parent == tmp_path / "path_fits" and target.is_file()
    assert target.name.startswith(pf.file_sha256(HAMNER))
    stamp = target.stat().st_mtime_ns
    second = pf.load_or_fit(HAMNER, CHEAP)
    assert second == first and target.stat().st_mtime_ns == stamp  # loaded, not refitted
    target.write_text(target.read_text()[: len(target.read_text()) // 2])  # a damaged file
    third = pf.load_or_fit(HAMNER, CHEAP)
    assert [f.coefficients for f in third.fits] == [f.coefficients for f in first.fits]
    assert pf.load_fits(target).fits == first.fits  # rewritten whole
    assert not list(target.parent.glob("*.tmp"))
    # a valid file under this key that belongs to another model file is refitted as well
    data = json.loads(target.read_text())
    data["model_sha256"] = "0" * 64
    target.write_text(json.dumps(data))
    assert pf.load_or_fit(HAMNER, CHEAP).model_sha256 == pf.file_sha256(HAMNER)
    # other settings, other file
    assert pf.cache_path(HAMNER, pf.FitSettings(max_order=4)) != target


def test_monomials_and_shift():
    exponents = pf.monomial_exponents(2, 3)
    assert len(exponents) == 10 and exponents[:3] == ((0, 0), (1, 0), (0, 1))
    rng = np.random.default_rng(0)
    coefficients = rng.normal(size=len(exponents))
    center, half = np.array([0.3, -1.0]), np.array([2.0, 0.5])
    theta = rng.uniform(-2, 2, (20, 2))
    in_u = pf.monomial_matrix((theta - center) / half, exponents) @ coefficients
    in_theta = pf.monomial_matrix(theta, exponents) @ pf.shift_exponents(exponents, coefficients, center, half)
    np.testing.assert_allclose(in_theta, in_u, rtol=0, atol=1e-12)

    # design_matrices: the derivatives of the monomials
    a, da = pf.design_matrices(theta, exponents)
    step = 1e-6
    for j in range(2):
        plus, minus = theta.copy(), theta.copy()
        plus[:, j] += step
        minus[:, j] -= step
        slope = (pf.monomial_matrix(plus, exponents) - pf.monomial_matrix(minus, exponents)) / (2 * step)
        np.testing.assert_allclose(da[j], slope, rtol=0, atol=1e-7)


def test_fit_a_subset_of_muscles(model):
    subset = pf.fit_paths(model, CHEAP, muscles=["vas_int_l", "soleus_r"], seed=7)
    assert subset.muscle_names() == ("soleus_r", "vas_int_l")  # model order
    assert subset.settings.seed == 7
    assert {name for name, _, _ in subset.ranges} == {"ankle_angle_r", "subtalar_angle_r", "knee_angle_l"}
    with pytest.raises(ValueError, match="unknown muscles"):
        pf.fit_paths(model, CHEAP, muscles=["no_such_muscle"])
