"""Comparison rules, tolerance families and the stored precision, on hand-made baselines."""

import pytest

from gaitstudy.regression import BaselineError, compare, load_tolerances
from gaitstudy.regression.baseline import SIGNIFICANT_DIGITS, _number

TOLERANCES = """version: 1
families:
  - {name: gains, patterns: ["gain_*"], rel: 0.01, abs: 0.0}
  - {name: angles, patterns: ["*_deg", "*_rad"], rel: 1.0e-3, abs: 0.01}
  - {name: other, patterns: ["*"], rel: 1.0e-4, abs: 0.0}
"""


@pytest.fixture
def tol(tmp_path):
    path = tmp_path / "tolerances.yaml"
    path.write_text(TOLERANCES)
    return load_tolerances(path)


def job(values, success=True, status="Solve_Succeeded", condition="A", subject=0):
    return {"condition": condition, "subject": subject, "success": success, "status": status, "values": values}


def study(**jobs):
    return {"study": "s", "jobs": jobs}


def test_first_matching_family_wins(tol):
    assert tol.family("gain_p_nm_per_rad").name == "gains"
    assert tol.family("theta_max_deg").name == "angles"
    assert tol.family("objective").name == "other"
    assert tol.family("theta_max_deg").allowed(100.0) == pytest.approx(0.11)


def test_within_and_beyond_tolerance(tol):
    base = study(a=job({"theta_max_deg": 100.0, "objective": 2.0}))
    ok = compare(base, study(a=job({"theta_max_deg": 100.1, "objective": 2.0001})), tol)
    assert not ok.problems and not ok.failed
    bad = compare(base, study(a=job({"theta_max_deg": 100.2, "objective": 2.0001})), tol)
    assert [(r.outcome, r.job) for r in bad.failed] == [("theta_max_deg", "A/0")]
    assert bad.failed[0].difference == pytest.approx(0.2) and bad.failed[0].tolerance == pytest.approx(0.11)


def test_failing_status_and_missing_values(tol):
    base = study(a=job({"objective": 1.0, "x_deg": 1.0}))
    failing = compare(base, study(a=job({}, success=False, status="Maximum_Iterations_Exceeded")), tol)
    assert {r.outcome: r.note for r in failing.failed} == {"success": "newly failing", "status": ""}
    status = compare(base, study(a=job({"objective": 1.0, "x_deg": 1.0}, status="Solved_To_Acceptable_Level")), tol)
    assert [r.outcome for r in status.failed] == ["status"]
    lost = compare(base, study(a=job({"objective": 1.0, "new_deg": 3.0})), tol)
    assert [(r.outcome, r.note) for r in lost.failed] == [("x_deg", "missing now")]
    assert any(r.outcome == "new_deg" and r.ok and r.note == "new value" for r in lost.rows)
    better = compare(study(a=job({}, success=False, status="Maximum_Iterations_Exceeded")),
                     study(a=job({"objective": 1.0})), tol)
    assert not [r for r in better.failed if r.outcome == "success"]


def test_nan_compares_equal_only_to_nan(tol):
    base = study(a=job({"t_s": "nan"}))
    assert not compare(base, study(a=job({"t_s": "nan"})), tol).failed
    assert compare(base, study(a=job({"t_s": 1.0})), tol).failed


def test_jobs_are_matched_by_condition_and_subject_and_a_changed_hash_is_a_mismatch(tol):
    base = study(a=job({"objective": 1.0}), b=job({"objective": 1.0}, subject=1))
    renamed = study(c=job({"objective": 1.5}), b=job({"objective": 1.0}, subject=1))
    strict = compare(base, renamed, tol)
    assert len(strict.problems) == 1 and "spec hash c" in strict.problems[0] and not strict.failed
    loose = compare(base, renamed, tol, match_specs=False)
    assert not loose.problems and len(loose.notes) == 1
    assert [(r.outcome, r.job) for r in loose.failed] == [("objective", "A/0")]
    extra = study(a=job({"objective": 1.0}), b=job({"objective": 1.0}, subject=1), d=job({}, subject=2))
    assert "not in the baseline" in compare(base, extra, tol).problems[0]
    assert "study mismatch" in compare(base, {"study": "t", "jobs": {}}, tol).problems[0]


def test_stored_precision_is_far_below_the_smallest_relative_tolerance():
    for value in (1.0 / 3.0, 12345.678901234, -2.0e-7 / 3.0):
        assert abs(_number(value) - value) <= 0.5 * 10.0 ** (1 - SIGNIFICANT_DIGITS) * abs(value)
    assert _number(float("nan")) == "nan" and _number(float("-inf")) == "-inf"


@pytest.mark.parametrize("text, message", [
    ("version: 2\nfamilies: []\n", "version: 1"),
    ("version: 1\nfamilies: [{name: a, patterns: ['*'], rel: 1.0e-12}]\n", "at least"),
    ("version: 1\nfamilies: [{name: a, patterns: [], rel: 0.1}]\n", "non-empty"),
    ("version: 1\nfamilies: [{name: a, patterns: ['*'], abs: -1}]\n", ">= 0"),
    ("version: 1\nfamilies: [{name: a, patterns: ['*'], abs: .nan}]\n", r"families\[0\]\.abs: must be a number >= 0"),
    ("version: 1\nfamilies: [{name: a, patterns: ['*'], spread: {rel: 0.1}}]\n", r"families\[0\]\.spread: expected"),
    ("version: 1\nfamilies: [{name: a, patterns: ['*'], matters: {rel: 0.1, abs: x}}]\n",
     r"families\[0\]\.matters\.abs: must be a number"),
])
def test_bad_tolerance_files_are_rejected(tmp_path, text, message):
    path = tmp_path / "t.yaml"
    path.write_text(text)
    with pytest.raises(BaselineError, match=message):
        load_tolerances(path)


def test_a_value_without_a_family_is_an_error(tmp_path):
    path = tmp_path / "t.yaml"
    path.write_text("version: 1\nfamilies: [{name: a, patterns: ['*_deg'], rel: 0.1}]\n")
    with pytest.raises(BaselineError, match="no family matches"):
        load_tolerances(path).family("objective")
