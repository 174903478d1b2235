"""The report of a random-start study (chapter V): Table IX analogue (metabolic rate of the best
solution of each final condition by every model, the lowest per model's row in bold), muscle use and the
figure 36 analogues, over the final conditions of the guess chains only."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from synthetic import N_NODES, make_replicated_study
from test_report_figures import assert_png

from gaitstudy.report import figures, tables
from gaitstudy.report.document import write_report
from gaitstudy.report.results import load_study, load_trajectory

OK, ACCEPTABLE = "Solve_Succeeded", "Solved_To_Acceptable_Level"
MAXITER, RESTORATION = "Maximum_Iterations_Exceeded", "Restoration_Failed"
# Two chains (E1 -> E2 -> E3, U1 -> U2 -> U3) and a condition without a guess (B).
GUESSES = {"E2": "E1", "E3": "E2", "U2": "U1", "U3": "U2"}
LEVELS = ("E1", "E2", "E3", "U1", "U2", "U3", "B")
FINAL = ["E3", "U3", "B"]
OBJECTIVES = {  # (subject, level) -> (status, objective) of replicates 1, 2, 3
    (0, "E1"): ((OK, 1.0), (OK, 0.9), (OK, 1.1)),
    (0, "E2"): ((OK, 0.8), (OK, 0.7), (MAXITER, 0.5)),
    (0, "E3"): ((OK, 0.62), (MAXITER, 0.3), (ACCEPTABLE, 0.6)),    # the failed 0.3 is never chosen
    (0, "U1"): ((OK, 2.0), (OK, 2.1), (OK, 2.2)),
    (0, "U2"): ((OK, 1.9), (OK, 1.8), (OK, 1.7)),
    (0, "U3"): ((OK, 1.5), (OK, 1.45), (RESTORATION, 1.0)),
    (0, "B"): ((OK, 3.0), (OK, 2.9), (None, None)),
    (1, "E1"): ((OK, 1.2), (OK, 1.3), (OK, 1.4)),
    (1, "E2"): ((OK, 0.9), (OK, 0.95), (OK, 0.85)),
    (1, "E3"): ((OK, 0.7), (OK, 0.75), (OK, 0.71)),
    (1, "U1"): ((OK, 2.5), (OK, 2.4), (OK, 2.6)),
    (1, "U2"): ((OK, 2.0), (OK, 2.1), (OK, 2.2)),
    (1, "U3"): ((MAXITER, 1.0), (RESTORATION, 1.1), (MAXITER, 1.2)),  # no success
    (1, "B"): ((MAXITER, 2.0), (OK, 3.3), (OK, 3.1)),
}
RESULTS = {(s, level, r + 1): cells[r] for (s, level), cells in OBJECTIVES.items() for r in range(3)}
BEST = {(0, "E3"): 3, (0, "U3"): 2, (0, "B"): 2, (1, "E3"): 1, (1, "U3"): None, (1, "B"): 3}
MODELS = ("umberger", "bhargava", "houdijk", "lichtwark", "minetti", "margaria", "kim")
# Metabolic rate base per model and level (W/kg); the intermediate levels are the lowest of all, so
# they would be bold if they were (wrongly) in the table.
BASE = {"umberger": (3.0, 2.5, 2.8), "bhargava": (2.0, 2.4, 2.6), "houdijk": (4.0, 3.0, 3.5),
        "lichtwark": (1.5, 1.7, 1.2), "minetti": (5.0, 5.5, 4.0), "margaria": (6.0, 5.0, 7.0),
        "kim": (1.0, 1.6, 1.3)}
UNUSED = {"U3": 6}  # the soleus (row 6 of each side) is left unused by the U3 solutions


def rates(s: int, level: str, r: int) -> dict:
    base = {m: dict(zip(FINAL, v)).get(level, 0.5) for m, v in BASE.items()}
    return {f"metabolic_rate_{m}_w_per_kg": base[m] + 0.1 * s + 0.01 * r for m in MODELS}


def excitations(s: int, level: str, r: int) -> np.ndarray:
    """(16, N): every muscle (both sides) its own amplitude; the UNUSED muscle zero on both sides."""
    phase = np.arange(N_NODES) / N_NODES
    amplitude = 0.05 * (np.arange(16) + 1) + 0.01 * r + 0.02 * s + 0.03 * LEVELS.index(level)
    u = amplitude[:, None] * (1.0 + np.sin(2 * np.pi * phase[None, :] + np.arange(16)[:, None])) / 2
    if level in UNUSED:
        u[[UNUSED[level], UNUSED[level] + 8]] = 0.0
    return u


def make(tmp_path, cycle="full"):
    return make_replicated_study(tmp_path, RESULTS, guesses=GUESSES, extra_outcomes=rates,
                                 controls=excitations, cycle=cycle)


@pytest.fixture()
def chained(tmp_path):
    return make(tmp_path)


def expected_best(truth: pd.DataFrame) -> pd.DataFrame:
    """The best successful replicate per subject and final condition, from the truth behind the files."""
    ok = truth[truth["success"] & truth["condition"].isin(FINAL)]
    return ok.sort_values("objective").groupby(["subject", "condition"]).head(1)


def test_final_conditions_are_the_ends_of_the_guess_chains(chained):
    results = load_study(chained.path)
    assert results.conditions() == list(LEVELS)
    assert tables.final_conditions(results) == FINAL


def test_without_guesses_every_condition_is_final(tmp_path):
    results = load_study(make_replicated_study(tmp_path, RESULTS).path)
    assert tables.final_conditions(results) == list(LEVELS)


def test_best_metabolic_table_holds_the_best_successful_replicate_of_each_final_condition(chained):
    table = tables.best_metabolic_table(load_study(chained.path))
    assert table[["subject", "condition"]].values.tolist() == [
        [0, "E3"], [1, "E3"], [0, "U3"], [1, "U3"], [0, "B"], [1, "B"]]
    chosen = {(s, c): job for s, c, job in table[["subject", "condition", "job_id"]].itertuples(index=False)}
    for (s, c), r in BEST.items():
        assert chosen[(s, c)] == (None if r is None else chained.ids[(s, c, r)])
    truth = chained.truth.set_index("job_id")
    assert not truth.loc[table["job_id"].dropna(), "success"].eq(False).any()
    assert list(table.columns) == ["subject", "condition", *[f"metabolic_rate_{m}_w_per_kg" for m in MODELS],
                                   "objective", "job_id", "unresolved"]
    assert (table["unresolved"] == 0).all()
    for row in table.dropna(subset=["job_id"]).itertuples(index=False):
        s, c = row.subject, row.condition
        assert row.objective == truth.at[row.job_id, "objective"]
        for m in MODELS:
            assert getattr(row, f"metabolic_rate_{m}_w_per_kg") == pytest.approx(rates(s, c, BEST[(s, c)])[
                f"metabolic_rate_{m}_w_per_kg"])
    no_success = table[(table["subject"] == 1) & (table["condition"] == "U3")]
    assert no_success[[f"metabolic_rate_{m}_w_per_kg" for m in MODELS]].isna().all(axis=None)


def markdown_cells(text: str) -> pd.DataFrame:
    lines = [line.strip().strip("|").split("|") for line in text.splitlines()]
    header, body = [c.strip() for c in lines[0]], [[c.strip() for c in row] for row in lines[2:]]
    return pd.DataFrame(body, columns=header)


def test_table_ix_has_a_row_per_model_and_bolds_the_lowest_rate_of_each_row(chained):
    """The dissertation's layout: columns the final conditions, rows the rating models (per subject)."""
    table = tables.best_metabolic_table(load_study(chained.path))
    cells = markdown_cells(tables.best_metabolic_markdown(table))
    assert list(cells.columns) == ["subject", "rated by", *FINAL]
    extras = ["objective", "unresolved", "job_id"]
    assert cells["rated by"].tolist() == 2 * ([f"{m} (W/kg)" for m in MODELS] + extras)
    best = expected_best(chained.truth)
    for m in MODELS:
        column = f"metabolic_rate_{m}_w_per_kg"
        lowest = {(int(s), c) for s, c in best.loc[best.groupby("subject")[column].idxmin(), ["subject", "condition"]]
                  .itertuples(index=False)}
        row = cells[cells["rated by"] == f"{m} (W/kg)"].set_index("subject")
        bold = {(int(s), c) for s in row.index for c in FINAL
                if row.at[s, c].startswith("**") and row.at[s, c].endswith("**")}
        assert bold == lowest, m
    umberger = cells[cells["rated by"] == "umberger (W/kg)"].set_index("subject")
    assert umberger.at["0", "U3"] == f"**{2.5 + 0.02:.4g}**"
    assert umberger.at["1", "B"] == f"**{2.8 + 0.1 + 0.03:.4g}**"  # subject 1 has no U3 solution: its lowest is B
    assert umberger.at["1", "U3"] == ""
    assert not cells[cells["rated by"].isin(extras)][FINAL].apply(lambda c: c.str.contains(r"\*")).any(axis=None)


def hand_muscle_use(path, side_rows) -> tuple[np.ndarray, np.ndarray]:
    """(peak, mean) per muscle of the stored controls, the right side over the whole cycle."""
    with np.load(path) as data:
        u = data["signal_controls"]
        header = json.loads(str(data["header"]))
    right = u[side_rows] if header["problem"]["cycle"] == "full" else np.hstack([u[:8], u[8:]])
    return right.max(axis=1), right.mean(axis=1)


@pytest.mark.parametrize("cycle", ["full", "half"])
def test_muscle_use_equals_a_hand_computation_from_the_stored_controls(tmp_path, cycle):
    built = make(tmp_path, cycle)
    results = load_study(built.path)
    best = tables.best_replicates(results)
    trajectories = [load_trajectory(results.trajectory_path(j)) for j in best["best_job_id"].dropna()]
    use = tables.muscle_use_table(best, trajectories)
    assert len(use) == 8 * 5 and set(use["side"]) == {"right"}
    assert use["muscle"].tolist()[:8] == ["iliopsoas", "glutei", "hamstrings", "rectus", "vasti",
                                          "gastrocnemius", "soleus", "tibialis_anterior"]
    for (s, c), r in BEST.items():
        rows = use[(use["subject"] == s) & (use["condition"] == c)]
        if r is None:
            assert rows.empty
            continue
        job = built.ids[(s, c, r)]
        assert rows["job_id"].eq(job).all()
        peak, mean = hand_muscle_use(results.trajectory_path(job), slice(0, 8))
        np.testing.assert_allclose(rows["peak_excitation"], peak, rtol=1e-12)
        np.testing.assert_allclose(rows["mean_excitation"], mean, rtol=1e-12)
    unused = use[use["condition"] == "U3"].set_index("muscle")
    assert unused.at["soleus", "peak_excitation"] == 0.0 and unused.at["vasti", "peak_excitation"] > 0.2


def test_excitation_curves_of_a_half_cycle_take_the_other_side_for_the_second_half(tmp_path):
    built = make(tmp_path, "half")
    traj = load_trajectory(built.path / "jobs" / built.ids[(0, "E3", 3)] / "trajectory.npz")
    u = excitations(0, "E3", 3)
    curves = figures.excitation_curves(traj)
    assert curves.shape == (8, 101)
    np.testing.assert_allclose(curves[:, 0], u[:8, 0])
    np.testing.assert_allclose(curves[:, 50], u[8:, 0])  # 50 %: the left side's first point, mirrored


def test_report_of_a_random_start_study(chained):
    report = write_report(chained.path)
    text = report.read_text()
    folder = report.parent
    assert "## Best solutions of the final conditions (Table IX and figure 36 analogues)" in text
    assert "Bold: in each row, the lowest metabolic rate (per subject)" in text
    for table in ("best_metabolic", "muscle_use"):
        assert f"](tables/{table}.csv)" in text and (folder / "tables" / f"{table}.md").is_file()
    written = pd.read_csv(folder / "tables" / "best_metabolic.csv")
    assert sorted(set(written["condition"])) == sorted(FINAL)
    assert "**" in (folder / "tables" / "best_metabolic.md").read_text()
    assert set(pd.read_csv(folder / "tables" / "muscle_use.csv")["condition"]) == set(FINAL)
    for name in ("best_joint_angles", "best_excitations"):
        assert f"](figures/{name}.png)" in text
    assert_png(folder / "figures" / "best_joint_angles.png", 1000, 900)
    assert_png(folder / "figures" / "best_excitations.png", 1000, 1100)


def test_no_best_solutions_without_replicates_or_for_other_tasks(reported, tmp_path):
    _, report = reported
    assert "best_metabolic" not in report.read_text()
    built = make(tmp_path)
    meta = json.loads((built.path / "study.json").read_text())
    (built.path / "study.json").write_text(json.dumps({**meta, "task": "reaching"}))
    text = write_report(built.path).read_text()
    assert "## Replicates" in text and "best_metabolic" not in text and "best_excitations" not in text


def test_unresolved_solutions_are_never_the_best(tmp_path):
    """A success with a negative net contractile-element power (energy from an unresolved fast motion)
    is left out of the Table IX analogue and of the report's resolved replicates table even with the
    lowest objective, and counted; the replicates table still shows the plain best."""
    def power(s, level, r):
        return {**rates(s, level, r), "ce_power_net_w_per_kg": -4.0 if (s, level, r) == (1, "E3", 1) else 0.8}

    study = make_replicated_study(tmp_path, RESULTS, guesses=GUESSES, extra_outcomes=power,
                                  controls=excitations)
    results = load_study(study.path)
    table = tables.best_metabolic_table(results).set_index(["subject", "condition"])
    assert table.at[(1, "E3"), "job_id"] == study.ids[(1, "E3", 3)]   # objective 0.71, not 0.70
    assert table.at[(1, "E3"), "unresolved"] == 1
    assert table.drop(index=(1, "E3"))["unresolved"].eq(0).all()
    plain = tables.replicate_table(results).set_index(["subject", "condition"])
    assert plain.at[(1, "E3"), "best_job_id"] == study.ids[(1, "E3", 1)]
    assert "unresolved" not in plain.columns
    report = write_report(study.path)
    resolved = pd.read_csv(report.parent / "tables" / "replicates_resolved.csv").set_index(["subject", "condition"])
    assert resolved.at[(1, "E3"), "best_job_id"] == study.ids[(1, "E3", 3)]
    assert resolved.at[(1, "E3"), "unresolved"] == 1
    assert resolved.drop(index=(1, "E3"))["unresolved"].eq(0).all()
    assert "](tables/replicates_resolved.csv)" in report.read_text()
