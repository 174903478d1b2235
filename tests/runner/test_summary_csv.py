"""summary.csv's layout (gaitstudy.runner.summary.write_summary_csv)."""

from types import SimpleNamespace

import pandas as pd

from gaitstudy.runner import summary


def test_columns_of_every_row_in_order_with_empty_cells(tmp_path, monkeypatch):
    rows = [{"job_id": "a", "task": "gait", "subject": 0, "condition": "ABLE", "model": "ABLE",
             "status": "Solve_Succeeded", "success": True, "iterations": 392, "wall_time_s": 5.5,
             "objective": 0.1, "term_tracking": 0.25, "weight_effort": 10.0, "peak": float("nan"), "extra": None},
            {"job_id": "b", "task": "gait", "subject": 1, "condition": "ABLE", "model": "ABLE", "status": "not run"}]
    monkeypatch.setattr(summary, "summary_rows", lambda plan, store: rows)
    plan = SimpleNamespace(study=SimpleNamespace(factors=[SimpleNamespace(name="model")], replicates=1))
    summary.write_summary_csv(plan, SimpleNamespace(root=tmp_path))
    lines = (tmp_path / "summary.csv").read_text().splitlines()
    assert lines == [
        "job_id,task,subject,condition,model,status,success,iterations,wall_time_s,objective,"
        "term_tracking,weight_effort,peak,extra",
        "a,gait,0,ABLE,ABLE,Solve_Succeeded,True,392,5.5,0.1,0.25,10.0,,",
        "b,gait,1,ABLE,ABLE,not run,,,,,,,,"]
    table = pd.read_csv(tmp_path / "summary.csv")
    assert table.success.isna().tolist() == [False, True] and table.objective[0] == 0.1
