"""The gait3d task: its options (defaults of eq 4.14 and section 4.2.3, refusals named by option path),
the study's subjects (3D muscle factors drawn per subject, the same in every condition), the pure
outcome functions on hand-made arrays, and one real solve at 8 points with the friction smoothed
(v0 = 0.3 m/s for the model itself, so the cold path is one solve; measured 50 s, 354 IPOPT iterations,
with another solve running on the second core)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from gaitstudy.cli import app
from gaitstudy.runner.plan import load_plan
from gaitstudy.tasks import TASKS, TaskError
from gaitstudy.tasks.options import OptionsError, parse
from gaitstudy.tasks.options.gait3d import (EQ_4_14_WEIGHTS, FRICTION_VELOCITIES_M_PER_S, FRICTION_VELOCITY_M_PER_S,
                                            UNSUPPORTED_TERMS, Gait3DOptions)
from gaitstudy.tasks.options.standing3d import MODEL_HEIGHT_M, MODEL_MASS_KG

ROOT = Path(__file__).resolve().parents[2]
STUDY = ROOT / "studies" / "alignment_3d.yaml"
SUBJECT = {"index": 3, "mass_kg": 68.0, "height_m": 1.74, "muscle_factors": {}, "seed": 4, "muscle_sd": 0.05}


def issue_paths(options) -> list[str]:
    with pytest.raises(OptionsError) as info:
        parse(Gait3DOptions, options)
    return [".".join(["options", *map(str, loc)]) for loc, _ in info.value.issues]


# ------------------------------------------------------------------------------ options
def test_defaults_are_section_4_2s_problem():
    problem = parse(Gait3DOptions, {}).gait_problem()
    assert (problem.nodes, problem.scheme, problem.cycle, problem.speed_m_per_s) == (60, "backward_euler", "full", 1.0)
    assert problem.duration_s is None and problem.weights == EQ_4_14_WEIGHTS
    assert EQ_4_14_WEIGHTS == {"tracking": 1.0, "effort": 150.0, "trunk": 0.5, "shoulder": 10.0, "regularisation": 1e-3}
    assert problem.solver.tol == 1e-4
    opts = parse(Gait3DOptions, None)
    assert opts.model.side is None and opts.model.friction_velocity_m_per_s == FRICTION_VELOCITY_M_PER_S
    assert opts.start.friction_velocities_m_per_s == FRICTION_VELOCITIES_M_PER_S


def test_the_constants_spelt_without_casadi_agree_with_the_core():
    from gaitstudy.model.osim import gait3d, gait3d_interface
    from gaitstudy.ocp import continuation
    assert UNSUPPORTED_TERMS == gait3d_interface.UNSUPPORTED_TERMS
    assert FRICTION_VELOCITIES_M_PER_S == continuation.FRICTION_VELOCITIES
    assert FRICTION_VELOCITY_M_PER_S == gait3d.FRICTION_VELOCITY_M_PER_S


def test_alignment_and_weights_reach_the_problem_and_the_model_options():
    opts = parse(Gait3DOptions, {"model": {"prosthesis": "left", "alignment": {"abduction_deg": -10, "lateral_mm": 20}},
                                 "problem": {"weights": {"tracking": 1, "effort": 20}, "nodes": 20},
                                 "solver": {"tol": 1e-6, "max_iter": 500}})
    assert opts.model.side == "l"
    assert opts.model.alignment.blocks()["alignment_abduction"] == pytest.approx(math.radians(-10))
    assert opts.model.alignment.blocks()["alignment_ml"] == pytest.approx(0.02)
    problem = opts.gait_problem()
    assert problem.weights == {"tracking": 1.0, "effort": 20.0} and problem.nodes == 20
    assert (problem.solver.tol, problem.solver.max_iter) == (1e-6, 500)


@pytest.mark.parametrize("options, field", [
    ({"model": {"alignment": {"flexion_deg": 5}}}, "options.model.alignment.flexion_deg"),  # no prosthesis
    ({"model": {"prosthesis": "right", "alignment": {"rotation_deg": 25}}}, "options.model.alignment.rotation_deg"),
    ({"model": {"prosthesis": "right", "alignment": {"lateral_mm": "5"}}}, "options.model.alignment.lateral_mm"),
    ({"model": {"prosthesis": "right", "alignment": {"valgus_deg": 5}}}, "options.model.alignment.valgus_deg"),
    ({"model": {"prosthesis": "both"}}, "options.model.prosthesis"),
    ({"model": {"friction_velocity_m_per_s": 0}}, "options.model.friction_velocity_m_per_s"),
    ({"problem": {"weights": {"effort": -1}}}, "options.problem.weights.effort"),
    ({"problem": {"weights": {"metabolic": 1}}}, "options.problem.weights.metabolic"),  # refused by the 3D spec
    ({"problem": {"weights": {"asymmetry": 1}}}, "options.problem.weights.asymmetry"),
    ({"problem": {"weights": {"effort": 1e7}}}, "options.problem.weights.effort"),
    ({"problem": {"nodes": 3}}, "options.problem.nodes"),
    ({"problem": {"nodes": 20.0}}, "options.problem.nodes"),
    ({"problem": {"cycle": "half"}}, "options.problem.cycle"),
    ({"problem": {"duration_bounds_s": [1.5, 0.5]}}, "options.problem.duration_bounds_s"),
    ({"problem": {"speed_m_per_s": -1}}, "options.problem.speed_m_per_s"),
    ({"start": {"friction_velocities_m_per_s": [0.01, 0.1]}}, "options.start.friction_velocities_m_per_s"),
    ({"start": {"friction_velocities_m_per_s": [0.1, 0.0]}}, "options.start.friction_velocities_m_per_s.1"),
    ({"start": {"guess": "winter"}}, "options.start.guess"),
    ({"subject": {"mass_kg": 75, "bmi_kg_per_m2": 5}}, "options.subject.bmi_kg_per_m2"),
    ({"solver": {"tol": 0}}, "options.solver.tol"),
    ({"solver": {"max_iter": 0}}, "options.solver.max_iter"),
])
def test_bad_options_are_refused_naming_the_option(options, field):
    assert field in issue_paths(options)


def test_the_task_is_registered_with_subjects_and_solve_refuses_what_validate_refuses():
    task = TASKS["gait3d"]
    assert task.subjects and task.options is Gait3DOptions and task.unused_with_guess == ("start",)
    with pytest.raises(TaskError, match="options.problem.nodes"):
        task.solve({"problem": {"nodes": 3}}, 0, None, subject=SUBJECT)


# ------------------------------------------------------------------------------ the study and its subjects
def test_the_alignment_study_is_table_iii_for_20_subjects(tmp_path):
    plan = load_plan(STUDY, tmp_path)
    assert len(plan.jobs) == 360 and len({j.subject for j in plan.jobs}) == 20
    by = {(j.subject, j.condition): j for j in plan.jobs}
    conditions = {c for _, c in by}
    assert len(conditions) == 18 and "ABLE" in conditions and "TTA/REF" in conditions
    for s in range(20):
        assert by[s, "ABLE"].guess is None and by[s, "TTA/REF"].guess == by[s, "ABLE"].id
        assert all(by[s, c].guess == by[s, "TTA/REF"].id for c in conditions - {"ABLE", "TTA/REF"})
        subjects = {repr(by[s, c].spec["subject"]) for c in conditions}
        assert len(subjects) == 1  # one body in every condition
    assert by[0, "TTA/ADD2"].spec["options"]["model"] == {"prosthesis": "right", "alignment": {"abduction_deg": -10}}
    assert by[0, "ABLE"].spec["subject"]["seed"] == 4 and by[0, "ABLE"].spec["subject"]["muscle_sd"] == 0.05
    assert plan.study.analysis.correction == "bonferroni" and len(plan.study.analysis.outcomes) == 10
    assert plan.study.analysis.outcomes[-1] == "cost_of_transport_umberger_j_per_kg_m"


def test_validate_accepts_a_gait3d_study_with_and_without_subjects(tmp_path):
    text = STUDY.read_text().replace("count: 20", "count: 2")
    (tmp_path / "with.yaml").write_text(text)
    result = CliRunner().invoke(app, ["validate", str(tmp_path / "with.yaml"), "--out", str(tmp_path / "out")])
    assert result.exit_code == 0, result.output
    assert "36 jobs in 18 conditions" in result.output
    start, stop = text.index("subjects:"), text.index("factors:")
    (tmp_path / "without.yaml").write_text(text[:start] + text[stop:])
    result = CliRunner().invoke(app, ["validate", str(tmp_path / "without.yaml"), "--out", str(tmp_path / "out")])
    assert result.exit_code == 0, result.output
    assert "18 jobs in 18 conditions" in result.output


def test_planar_subjects_carry_no_3d_stream(tmp_path):
    plan = load_plan(ROOT / "studies" / "alignment.yaml", tmp_path)
    assert set(plan.jobs[0].spec["subject"]) == {"index", "mass_kg", "height_m", "muscle_factors"}


@pytest.fixture(scope="module")
def able():
    from gaitstudy.tasks.standing3d import model_of
    return model_of(None)


def test_subject_factors_are_per_muscle_pair_and_deterministic(able):
    from gaitstudy.tasks.gait3d import muscle_factors, muscle_pairs
    muscles = able.muscles
    pairs, _ = muscle_pairs(muscles)
    assert len(muscles) == 92 and len(pairs) == 46 and "ercspn" in pairs
    a = muscle_factors(able, SUBJECT)
    assert set(a) == {"fiso_n", "lceopt_m", "vmax_lceopt_per_s", "t_act_s", "t_deact_s", "width_sq"}
    b = muscle_factors(able, dict(SUBJECT))
    for name, values in a.items():
        np.testing.assert_array_equal(values, b[name])
        for i, m in enumerate(muscles):
            if m.endswith("_r"):
                assert values[i] == values[muscles.index(m[:-2] + "_l")]  # r and l share a factor
    other = muscle_factors(able, {**SUBJECT, "index": 4})
    assert not np.any(a["fiso_n"] == other["fiso_n"])
    flat = muscle_factors(able, {**SUBJECT, "muscle_sd": 0.0})
    assert all(np.all(v == 1.0) for v in flat.values())
    with pytest.raises(TaskError, match="seed and muscle_sd"):
        muscle_factors(able, {"index": 0, "mass_kg": 70.0, "height_m": 1.7})
    with pytest.raises(TaskError, match="subject: subject 3: drew a non-positive"):
        muscle_factors(able, {**SUBJECT, "muscle_sd": 0.49})


def test_subject_factors_have_the_studys_sd_over_many_subjects(able):
    from gaitstudy.tasks.gait3d import muscle_factors, muscle_pairs
    _, which = muscle_pairs(able.muscles)
    first = [which.index(k) for k in range(46)]  # one muscle per pair
    draws = np.array([[muscle_factors(able, {**SUBJECT, "index": i})[b][first]
                       for b in ("fiso_n", "t_deact_s")] for i in range(300)])
    assert draws.mean() == pytest.approx(1.0, abs=0.002)
    assert draws.std() == pytest.approx(0.05, rel=0.03)


def test_the_subject_sets_the_body_of_the_model(able):
    from gaitstudy.tasks.gait3d import parameters
    model = able
    opts = parse(Gait3DOptions, {"model": {"friction_velocity_m_per_s": 0.01}})
    P = model.param_layout.unpack(parameters(model, opts, SUBJECT))
    assert P["mass_scale"][0] * model.model_mass_kg == pytest.approx(68.0)
    assert P["length_scale"][0] * model.reference_height_m == pytest.approx(1.74)
    assert P["friction_velocity_m_per_s"][0] == 0.01
    P0 = model.param_layout.unpack(model.p0)
    ratio = P["fiso_n"] / P0["fiso_n"]
    assert np.std(ratio) == pytest.approx(0.05, rel=0.3) and not np.allclose(ratio, ratio[0])
    Q = model.param_layout.unpack(parameters(model, opts))  # no study subject: options.subject
    assert Q["mass_scale"][0] * model.model_mass_kg == pytest.approx(opts.subject.mass_kg)
    np.testing.assert_array_equal(Q["fiso_n"], P0["fiso_n"])


# ------------------------------------------------------------------------------ outcome functions
def test_hip_angle_peaks_are_the_signed_extremes_in_degrees():
    from gaitstudy.tasks.gait3d import hip_angle_peaks
    phase = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    angles = {}
    for k, s in enumerate(("r", "l")):
        angles[f"hip_flexion_{s}"] = np.radians(12 + 20 * np.sin(phase + k))      # 32 .. -8 deg
        angles[f"hip_adduction_{s}"] = np.radians(-2 + 7 * np.cos(phase))         # 5 .. -9 deg
        angles[f"hip_rotation_{s}"] = np.radians(np.full(40, -4.0 - k))           # constant
    out = hip_angle_peaks(angles)
    assert len(out) == 12
    for s, k in (("r", 0), ("l", 1)):
        expected = np.degrees(angles[f"hip_flexion_{s}"])
        assert out[f"peak_hip_flexion_{s}_deg"] == pytest.approx(expected.max())
        assert out[f"peak_hip_extension_{s}_deg"] == pytest.approx(expected.min())
        assert out[f"peak_hip_adduction_{s}_deg"] == pytest.approx(5.0)
        assert out[f"peak_hip_abduction_{s}_deg"] == pytest.approx(-9.0)
        assert out[f"peak_hip_internal_rotation_{s}_deg"] == pytest.approx(-4.0 - k)
        assert out[f"peak_hip_external_rotation_{s}_deg"] == pytest.approx(-4.0 - k)
    assert out["peak_hip_flexion_r_deg"] == pytest.approx(32.0, abs=0.1)


def test_joint_load_and_grf_peaks_against_hand_values():
    from gaitstudy.tasks.gait3d import grf_peaks, joint_load_peaks
    loads = {"hip_force_per_kg_r": np.array([3.0, 12.5, 7.0]), "hip_force_per_kg_l": np.array([11.0, 2.0, 1.0]),
             "knee_force_per_kg_r": np.array([9.0, 9.5, 1.0]), "knee_force_per_kg_l": np.array([0.5, 0.4, 8.0]),
             "knee_abduction_moment_per_kg_m_r": np.array([-0.05, 0.16, 0.02]),
             "knee_abduction_moment_per_kg_m_l": np.array([-0.02, -0.01, -0.03])}
    assert joint_load_peaks(loads) == {
        "peak_hip_force_r_n_per_kg": 12.5, "peak_hip_force_l_n_per_kg": 11.0, "peak_knee_force_r_n_per_kg": 9.5,
        "peak_knee_force_l_n_per_kg": 8.0, "peak_knee_abduction_moment_r_nm_per_kg_m": 0.16,
        "peak_knee_abduction_moment_l_nm_per_kg_m": -0.01}
    grf = np.array([[-0.2, 0.1, 0.25], [0.0, 1.1, 0.9], [-0.05, 0.02, -0.08],     # right Fx, Fy, Fz
                    [0.15, -0.1, 0.0], [1.2, 0.0, 0.7], [0.06, -0.01, 0.03]])    # left
    out = grf_peaks(grf)
    assert out["peak_grf_vertical_r_bw"] == 1.1 and out["peak_grf_vertical_l_bw"] == 1.2
    assert out["peak_grf_propulsive_r_bw"] == 0.25 and out["peak_grf_braking_r_bw"] == 0.2
    assert out["peak_grf_propulsive_l_bw"] == 0.15 and out["peak_grf_braking_l_bw"] == 0.1
    # ground z points right: lateral is +z on the right foot and -z on the left
    assert out["peak_grf_lateral_r_bw"] == 0.02 and out["peak_grf_medial_r_bw"] == 0.08
    assert out["peak_grf_lateral_l_bw"] == 0.01 and out["peak_grf_medial_l_bw"] == 0.06


def test_tracking_rms_activations_and_cycle_against_hand_values():
    from gaitstudy.tasks.gait3d import activation_summary, cycle_outcomes, tracking_rms
    ref = {"knee_angle_r": np.zeros(4), "hip_flexion_l": np.full(4, 0.1)}
    angles = {"knee_angle_r": np.array([0.01, -0.01, 0.01, -0.01]), "hip_flexion_l": np.array([0.1, 0.1, 0.1, 0.14])}
    out = tracking_rms(angles, ref)
    assert out["tracking_rms_knee_angle_r_deg"] == pytest.approx(math.degrees(0.01))
    assert out["tracking_rms_hip_flexion_l_deg"] == pytest.approx(math.degrees(0.02))
    a = np.array([[0.2, 0.4], [0.0, 0.0], [0.6, 0.8]])
    out = activation_summary(a, np.array([True, False, True]))
    assert out == pytest.approx({"activation_mean": 0.5, "activation_peak": 0.8, "activation_mean_square": 0.3})
    assert cycle_outcomes(1.2, 1.0, 70.0, 1.75)["stride_length_m"] == pytest.approx(1.2)


def test_metabolic_costs_are_the_models_of_appendix_a_on_the_muscles_present():
    """Per-muscle signals differ (a swapped row or axis would show) and the muscles a prosthesis removes
    carry absurd values that must not count; the expected cost is metabolics.original summed by hand."""
    from types import SimpleNamespace

    from gaitstudy import metabolics
    from gaitstudy.model.osim.fibre_types import metabolic_properties
    from gaitstudy.tasks.gait3d import metabolic_costs
    from gaitstudy.tasks.standing3d import model_of
    tta = model_of("r")
    props, present = metabolic_properties(tta, tta.p0)
    rng = np.random.default_rng(7)
    n = 6
    lceopt = np.asarray(tta.param_layout.unpack(tta.p0)["lceopt_m"]).reshape(-1, 1)
    signals = {"activations": rng.uniform(0.05, 0.6, (tta.nm, n)), "lce_m": lceopt * rng.uniform(0.8, 1.2, (tta.nm, n)),
               "vce_m_per_s": lceopt * rng.uniform(-2, 2, (tta.nm, n)), "ce_forces": rng.uniform(10, 500, (tta.nm, n)),
               "force_length": rng.uniform(0.5, 1.0, (tta.nm, n))}
    controls = np.vstack([rng.uniform(0.0, 0.8, (tta.nm, n)), np.zeros((tta.nu - tta.nm, n))])
    removed = np.setdiff1d(np.arange(tta.nm), present)
    for rows in (*signals.values(), controls):
        rows[removed] = 1e6
    sol = SimpleNamespace(model_p=tta.p0, model={"mass_kg": 70.0}, step_s=0.2, speed_m_per_s=1.25)
    out = metabolic_costs(tta, sol, signals, controls)
    sample = metabolics.MuscleSample(u=controls[present].T, a=signals["activations"][present].T,
                                     lce=signals["lce_m"][present].T, vce=signals["vce_m_per_s"][present].T,
                                     fce=signals["ce_forces"][present].T, fl=signals["force_length"][present].T)
    assert set(out) == {f"{kind}_{m}_{unit}" for m in metabolics.MUSCLE_MODELS
                        for kind, unit in (("metabolic_rate", "w_per_kg"), ("cost_of_transport", "j_per_kg_m"))}
    for m in metabolics.MUSCLE_MODELS:
        rate = metabolics.original.energy_rate(m, sample, props).sum(axis=1).mean() / 70.0
        assert out[f"metabolic_rate_{m}_w_per_kg"] == pytest.approx(rate, rel=1e-12)
        assert out[f"cost_of_transport_{m}_j_per_kg_m"] == pytest.approx(rate / 1.25, rel=1e-12)


# ------------------------------------------------------------------------------ one real solve
SOLVE_OPTIONS = {"model": {"prosthesis": "right", "friction_velocity_m_per_s": 0.3}, "problem": {"nodes": 8},
                 "start": {"friction_velocities_m_per_s": []}, "solver": {"compile": False}}


@pytest.fixture(scope="module")
def solved(tmp_path_factory):
    from gaitstudy.tasks.gait3d import solve
    result = solve(SOLVE_OPTIONS, 0, None)  # the options' subject: the unscaled model, as the reference guess
    path = tmp_path_factory.mktemp("gait3d") / "trajectory.npz"
    if result.save is not None:
        result.save(path)
    return result, path


def test_a_tiny_cold_solve_gives_a_gait_and_its_outcomes(solved):
    result, path = solved
    assert result.success, result.status
    assert set(result.terms) == set(EQ_4_14_WEIGHTS) and result.weights == EQ_4_14_WEIGHTS
    assert result.objective == pytest.approx(sum(result.weights[t] * result.terms[t] for t in result.terms))
    assert result.attempts[0]["start"] == "reference_data -> v0 0.3 m/s"
    assert [step["friction_velocity_m_per_s"] for step in result.attempts[0]["chain"]] == [0.3]
    out = result.outcomes
    for s in ("r", "l"):
        for name in ("flexion", "extension", "adduction", "abduction", "internal_rotation", "external_rotation"):
            assert f"peak_hip_{name}_{s}_deg" in out
        assert out[f"peak_hip_flexion_{s}_deg"] > out[f"peak_hip_extension_{s}_deg"]
        assert 0.8 < out[f"peak_grf_vertical_{s}_bw"] < 2.0
        assert 3.0 < out[f"peak_hip_force_{s}_n_per_kg"] < 40.0 and 3.0 < out[f"peak_knee_force_{s}_n_per_kg"] < 40.0
        assert abs(out[f"peak_knee_abduction_moment_{s}_nm_per_kg_m"]) < 1.0
    assert out["mass_kg"] == pytest.approx(MODEL_MASS_KG) and out["height_m"] == pytest.approx(MODEL_HEIGHT_M, abs=1e-3)
    assert 0.4 <= out["duration_s"] <= 2.0 and out["stride_length_m"] == pytest.approx(out["duration_s"])
    assert len([k for k in out if k.startswith("tracking_rms_")]) == 17
    assert all(out[k] < 20.0 for k in out if k.startswith("tracking_rms_"))
    assert 0 < out["activation_mean"] < out["activation_peak"] <= 1.0
    for m in ("umberger", "bhargava", "houdijk", "lichtwark", "minetti", "margaria"):
        assert 0.5 < out[f"cost_of_transport_{m}_j_per_kg_m"] < 50.0
        assert out[f"cost_of_transport_{m}_j_per_kg_m"] == pytest.approx(out[f"metabolic_rate_{m}_w_per_kg"])
    assert all(math.isfinite(v) for v in out.values())


def test_the_saved_trajectory_is_a_warm_start(solved):
    from gaitstudy.ocp.solution import Solution
    from gaitstudy.tasks.gait3d import BODY_TRANSLATIONS, parameters, warm_start
    from gaitstudy.tasks.standing3d import model_of
    result, path = solved
    sol = Solution.load(path)
    model = model_of("r")
    opts = parse(Gait3DOptions, SOLVE_OPTIONS)
    same = warm_start(model, path, parameters(model, opts))
    np.testing.assert_array_equal(same.X, sol.X)
    np.testing.assert_array_equal(same.U, sol.U)
    p = parameters(model, opts, {**SUBJECT, "height_m": 1.1 * MODEL_HEIGHT_M})
    other = warm_start(model, path, p)
    for name in BODY_TRANSLATIONS:
        i = model.coordinates.index(name)
        np.testing.assert_allclose(other.X[[i, model.nq + i]], sol.X[[i, model.nq + i]] * 1.1, rtol=1e-3)
    tx = model.coordinates.index("pelvis_tx")
    np.testing.assert_array_equal(other.X[tx], sol.X[tx])  # the progression is the speed's
    lceopt = [model.param_layout.unpack(q)["lceopt_m"] for q in (sol.model_p, p)]
    np.testing.assert_allclose(other.X[model.S], sol.X[model.S] * (lceopt[1] / lceopt[0])[:, None], rtol=1e-12)
    planar = Path(__file__).resolve().parents[2] / "gaitstudy" / "data" / "reference_gait.npz"
    with pytest.raises(TaskError, match="guess: .*reference_gait.npz is not a gait solution"):
        warm_start(model, planar, p)


def test_the_saved_trajectory_keeps_the_joint_loads_of_the_outcomes(solved):
    """The report's load figures read these signals: their maxima are the outcomes' peaks, and the
    femur-axis loads' force rows (F xyz, then M xyz): its norm per kg is the resultant force per kg."""
    result, path = solved
    with np.load(path) as saved:
        signals = {k[len("signal_"):]: saved[k] for k in saved.files if k.startswith("signal_")}
    for s in ("r", "l"):
        assert signals[f"hip_force_per_kg_{s}"].max() == pytest.approx(result.outcomes[f"peak_hip_force_{s}_n_per_kg"])
        assert signals[f"knee_abduction_moment_per_kg_m_{s}"].max() == pytest.approx(
            result.outcomes[f"peak_knee_abduction_moment_{s}_nm_per_kg_m"])
        for joint in ("hip", "knee"):
            load = signals[f"{joint}_load_femur_{s}"]
            assert load.shape == (6, 8)
            np.testing.assert_allclose(np.linalg.norm(load[:3], axis=0) / MODEL_MASS_KG,
                                       signals[f"{joint}_force_per_kg_{s}"].ravel(), rtol=1e-9)


def test_the_standing_start_is_the_standing_posture_moving_forward_on_1_bw(able):
    from gaitstudy.model.osim.standing import solve_standing
    from gaitstudy.ocp.problem import GaitProblem
    from gaitstudy.tasks.gait3d import standing_start
    start = standing_start(able, able.p0, GaitProblem(nodes=6, speed_m_per_s=1.2))
    standing = solve_standing(able, able.p0)
    tx, ty = able.coordinates.index("pelvis_tx"), able.coordinates.index("pelvis_ty")
    held = [i for i in range(able.nq) if i not in (tx, ty)]
    np.testing.assert_allclose(start.X[held], np.repeat(standing.x[held, None], 6, axis=1), atol=1e-12)
    np.testing.assert_allclose(np.diff(start.X[tx]), 1.2 * start.T / 6)
    assert start.speed == 1.2 and 0.9 < start.T < 1.5
    for k in range(6):
        grf = able.evaluate(start.X[:, k], np.zeros(able.nx), start.U[:, k])["grf_bw"]
        assert grf[1] + grf[4] == pytest.approx(1.0, abs=1e-4)
    assert np.all(start.U[:able.nm] == 0.05)


def test_a_failed_solve_is_a_failed_result():
    from gaitstudy.tasks.gait3d import solve
    result = solve({**SOLVE_OPTIONS, "solver": {"compile": False, "max_iter": 2}}, 0, None)
    assert not result.success and result.outcomes == {} and result.iterations == 2
    assert "Maximum_Iterations_Exceeded" in result.status


# ------------------------------------------------------------------------------ the shipped solution
def test_the_shipped_solution_starts_the_whole_friction_chain_on_another_body():
    """start.guess 'reference': the shipped 8-point solution (v0 0.1 m/s) carried to another body, then
    every friction step above the model's v0 (0.1, not the v0 0.01 below it) and the model's own (0.03
    m/s): the contact is smoothed again for the new body."""
    from gaitstudy.ocp.solution import Solution
    from gaitstudy.tasks.gait3d import REFERENCE_SOLUTIONS, solve
    shipped = Solution.load(REFERENCE_SOLUTIONS["reference"])
    assert shipped.nodes == 8 and shipped.speed_m_per_s == 1.0
    options = {"model": {"friction_velocity_m_per_s": 0.03}, "problem": {"nodes": 8},
               "start": {"guess": "reference", "friction_velocities_m_per_s": [0.1, 0.01]},
               "solver": {"compile": False, "tol": 1e-3}}
    result = solve(options, 0, None, subject=SUBJECT)
    assert result.success, result.status
    assert result.attempts[0]["start"] == ("shipped solution reference_gait3d.npz (v0 0.1 m/s) -> v0 0.1 m/s "
                                           "-> v0 0.03 m/s")
    assert [step["friction_velocity_m_per_s"] for step in result.attempts[0]["chain"]] == [0.1, 0.03]
    assert result.outcomes["mass_kg"] == pytest.approx(SUBJECT["mass_kg"])


def test_a_warm_start_smooths_the_contact_again_when_asked():
    """start.warm_friction_velocities_m_per_s: a job with a guess job (here the shipped 8-point file as
    the guess job's trajectory) solves at each step above the model's v0 (0.1, not 0.01), then at v0
    (0.03 m/s); without them it solves once, at v0."""
    from gaitstudy.tasks.gait3d import REFERENCE_SOLUTIONS, solve
    options = {"model": {"friction_velocity_m_per_s": 0.03}, "problem": {"nodes": 8},
               "start": {"warm_friction_velocities_m_per_s": [0.1, 0.01]}, "solver": {"compile": False, "tol": 1e-3}}
    result = solve(options, 0, REFERENCE_SOLUTIONS["reference"], subject=SUBJECT)
    assert result.success, result.status
    assert result.attempts[0]["start"] == "solution of the guess job -> v0 0.1 m/s -> v0 0.03 m/s"
    assert [step["friction_velocity_m_per_s"] for step in result.attempts[0]["chain"]] == [0.1, 0.03]
    options["start"] = {}
    once = solve(options, 0, REFERENCE_SOLUTIONS["reference"], subject=SUBJECT)
    assert [step["friction_velocity_m_per_s"] for step in once.attempts[0]["chain"]] == [0.03]


def test_a_shipped_solution_is_resampled_to_the_jobs_points_and_speed(able):
    """Each shipped solution is a solution of the model; carried to its own body and made a guess on
    twice its points at another speed, the even points keep every state and control (the periodic
    spline interpolates), pelvis_tx advances at the new speed and its rate is shifted by the change."""
    from gaitstudy.ocp.problem import GaitProblem
    from gaitstudy.ocp.solution import Solution
    from gaitstudy.ocp.solve import make_guess
    from gaitstudy.tasks.gait3d import REFERENCE_SOLUTIONS, carried
    tx = able.coordinates.index("pelvis_tx")
    for name, path in REFERENCE_SOLUTIONS.items():
        shipped = Solution.load(path)
        assert shipped.success and shipped.X.shape == (able.nx, shipped.nodes), name
        start = carried(able, shipped, shipped.model_p, name)
        speed = shipped.speed_m_per_s + 0.2
        guess = make_guess(able, GaitProblem(nodes=2 * shipped.nodes, speed_m_per_s=speed), start)
        expected = shipped.X.copy()
        expected[tx] += 0.2 * shipped.T * np.arange(shipped.nodes) / shipped.nodes
        expected[able.nq + tx] += 0.2
        assert np.allclose(guess.X[:, ::2], expected, rtol=0, atol=1e-12), name
        assert np.allclose(guess.U[:, ::2], shipped.U, rtol=0, atol=1e-12), name
