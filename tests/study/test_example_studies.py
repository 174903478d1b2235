"""Every example study in studies/, and the study of the shipped reference, validates and expands (nothing
is solved)."""

from pathlib import Path

import pytest

from gaitstudy.runner.plan import load_plan

ROOT = Path(__file__).resolve().parents[2]
STUDIES = sorted((ROOT / "studies").glob("*.yaml")) + [ROOT / "gaitstudy" / "data" / "reference_gait.yaml"]
EXPECTED_JOBS = {"able_bodied": 1, "smoke": 4, "reaching": 7, "pareto_tta": 7, "pendulum_swingup": 21,
                 "muscle_pendulum": 15, "alignment": 200, "alignment_starts": 200, "alignment_3d": 360,
                 "alignment_3d_pilot": 36}


def test_the_example_studies_are_there():
    assert set(EXPECTED_JOBS) <= {p.stem for p in STUDIES}


@pytest.mark.parametrize("path", STUDIES, ids=lambda p: p.stem)
def test_example_study_validates(path, tmp_path):
    plan = load_plan(path, tmp_path)
    assert plan.study.name == path.stem
    assert plan.study.description and path.read_text().startswith("# ")
    if path.stem in EXPECTED_JOBS:
        assert len(plan.jobs) == EXPECTED_JOBS[path.stem]
    assert not any(tmp_path.iterdir())
