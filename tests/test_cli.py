from pathlib import Path

from typer.testing import CliRunner

from gaitstudy.cli import app

runner = CliRunner()


def test_stand_reports_equilibrium():
    result = runner.invoke(app, ["stand", "--actuation", "torques", "--height", "1.7", "--mass", "70"])
    assert result.exit_code == 0, result.output
    assert "Solve_Succeeded" in result.output
    assert "vertical GRF right 0.500 BW, left 0.500 BW" in result.output


def test_bad_parameter_exits_2_and_names_it():
    result = runner.invoke(app, ["stand", "--prosthesis", "middle"])
    assert result.exit_code == 2
    assert "prosthesis.side" in result.output


def test_unknown_benchmark_exits_2():
    result = runner.invoke(app, ["bench", "nothing"])
    assert result.exit_code == 2
    assert "unknown benchmark" in result.output


def test_a_benchmark_that_yields_keeps_its_rows_when_it_stops(tmp_path, monkeypatch):
    """A long benchmark (bench gait3d) yields its rows: each is printed and written as it finishes, so a
    run that fails or is stopped later keeps the figures measured so far."""
    import json

    from gaitstudy import bench

    def long_bench():
        yield {"case": "first", "solve s": 1.5}
        raise RuntimeError("stopped in the second case")

    monkeypatch.setitem(bench.BENCHMARKS, "long", long_bench)
    result = runner.invoke(app, ["bench", "long", "--out", str(tmp_path)])
    assert result.exit_code != 0 and isinstance(result.exception, RuntimeError)
    assert "[bench long] case first, solve s 1.50" in result.output
    assert json.loads((tmp_path / "long.json").read_text())["rows"] == [{"case": "first", "solve s": 1.5}]
    assert [p.name for p in tmp_path.iterdir()] == ["long.json"]


def test_soleus_table_command(tmp_path):
    result = runner.invoke(app, ["soleus-table", "--csv", str(tmp_path / "soleus.csv")])
    assert result.exit_code == 0, result.output
    margaria = [line for line in result.output.splitlines() if line.startswith("margaria")][0]
    assert margaria.split()[3] == "0.00"  # isometric Margaria costs nothing
    assert (tmp_path / "soleus.csv").read_text().startswith("model,activation")


def test_report_of_a_folder_that_is_not_a_study_exits_2(tmp_path):
    result = CliRunner().invoke(app, ["report", str(tmp_path)])
    assert result.exit_code == 2
    assert str(tmp_path) in result.output and "study.json" in result.output


def test_validate_prints_the_job_table():
    study = Path(__file__).resolve().parents[1] / "studies" / "smoke.yaml"
    result = CliRunner().invoke(app, ["validate", str(study)])
    assert result.exit_code == 0
    assert result.output.count("TTA") == 2 and "valid; 4 jobs in 2 conditions" in result.output


def test_soleus_table_csv_into_a_missing_folder_creates_it(tmp_path):
    target = tmp_path / "missing" / "deeper" / "x.csv"
    result = runner.invoke(app, ["soleus-table", "--csv", str(target)])
    assert result.exit_code == 0, result.output
    assert target.read_text().startswith("model,activation")


def test_soleus_table_bad_epsilon_exits_2(tmp_path):
    for value in ("nan", "-1e-3", "inf"):
        result = runner.invoke(app, ["soleus-table", "--smooth", "--epsilon", value,
                                     "--csv", str(tmp_path / "x.csv")])
        assert result.exit_code == 2, (value, result.output)
        assert "--epsilon: must be a finite number >= 0" in result.output and "Traceback" not in result.output
    assert not (tmp_path / "x.csv").exists()


def test_out_naming_a_file_exits_2_and_writes_nothing(tmp_path):
    study = Path(__file__).resolve().parents[1] / "studies" / "smoke.yaml"
    out = tmp_path / "results.txt"
    out.write_text("keep me")
    for command in ("run", "validate"):
        result = runner.invoke(app, [command, str(study), "--out", str(out)])
        assert result.exit_code == 2, result.output
        assert f"--out {out}: is a file" in result.output
    assert out.read_text() == "keep me" and [p.name for p in tmp_path.iterdir()] == ["results.txt"]
