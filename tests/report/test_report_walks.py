"""The figure-45 analogue: noisy walks per number of intervals N_s and noise amplitude."""

import numpy as np
import pandas as pd
import pytest

from gaitstudy.report.walks import convergence_figure, convergence_table

ROWS = pd.DataFrame({
    "job_id": ["a", "b", "c", "d", "e", "f"],
    "cycles": [1, 1, 1, 5, 5, 1],
    "amplitude_nm": [10.0, 10.0, 10.0, 10.0, 10.0, 0.0],
    "objective": [1.10, 1.00, 1.06, 1.04, 1.05, 1.03],
    "swing_clearance_m_min": [0.002, 0.001, -0.004, 0.0005, 0.003, 0.0008],
    "swing_clearance_m_mean": [0.003, 0.0015, 0.001, 0.0009, 0.004, 0.0008],
})


def test_the_table_gives_the_best_replicate_and_the_spread_per_cell():
    table = convergence_table(ROWS).set_index(["cycles", "amplitude_nm"])
    assert list(table.index) == [(1, 0.0), (1, 10.0), (5, 10.0)]
    one = table.loc[(1, 10.0)]
    assert one["successful"] == 3 and one["best_job_id"] == "b"
    assert one["best_objective"] == 1.00
    assert one["mean_objective"] == pytest.approx(np.mean([1.10, 1.00, 1.06]))
    assert one["sd_objective"] == pytest.approx(np.std([1.10, 1.00, 1.06], ddof=1))
    assert one["best_mean_clearance_mm"] == pytest.approx(1.5)  # figure 45: the best job's mean
    assert one["best_min_clearance_mm"] == pytest.approx(1.0)  # the best job's, not the lowest
    assert one["min_clearance_mm"] == pytest.approx(-4.0)
    five = table.loc[(5, 10.0)]
    assert five["best_job_id"] == "d" and five["best_min_clearance_mm"] == pytest.approx(0.5)
    assert np.isnan(table.loc[(1, 0.0), "sd_objective"])  # one replicate: no SD


def test_the_figure_needs_two_numbers_of_intervals(tmp_path):
    path, notes = convergence_figure(ROWS, convergence_table(ROWS), tmp_path / "c.png")
    assert path.stat().st_size > 0 and notes == []
    single = ROWS[ROWS["cycles"] == 1]
    path, notes = convergence_figure(single, convergence_table(single), tmp_path / "d.png")
    assert path is None and "one number of cycles" in notes[0]
    assert not (tmp_path / "d.png").exists()
