"""The project's tolerance file against its own stored baselines: every value moved by its family's
measured cross-machine spread passes `gaitstudy check`'s comparison, moved by the smallest change
that matters fails, for every family (baselines/tolerances.yaml states both, with how they were
measured)."""

import copy
import math
from pathlib import Path

import pytest

from gaitstudy.regression import compare, load_tolerances
from gaitstudy.regression.baseline import as_float, read_baseline

BASELINES = Path(__file__).resolve().parents[2] / "baselines"
TOLERANCES = load_tolerances(BASELINES / "tolerances.yaml")
CATCH_ALL = "other"
MEASURED = [f for f in TOLERANCES.families if f.name != CATCH_ALL]


def stored() -> list[dict]:
    return [read_baseline(path) for path in sorted(BASELINES.glob("*.json"))]


def family_values(base: dict, family):
    """(job's values, name, value) of every finite value of ``family`` in a baseline."""
    for job in base["jobs"].values():
        for name, value in job["values"].items():
            x = as_float(value)
            if TOLERANCES.family(name) is family and isinstance(x, float) and math.isfinite(x):
                yield job["values"], name, x


def values_of(family) -> list[tuple[str, float]]:
    """(name, value) of every finite stored value of ``family``."""
    return [(name, x) for base in stored() for _, name, x in family_values(base, family)]


def moved(family, margin, sign: float) -> list:
    """The comparison rows of ``family`` after moving each of its stored values by sign * margin."""
    rows = []
    for base in stored():
        now = copy.deepcopy(base)
        for values, name, x in list(family_values(now, family)):
            values[name] = x + sign * margin.of(x)
        comparison = compare(base, now, TOLERANCES)
        assert not comparison.problems
        rows += [r for r in comparison.rows if r.family == family.name]
    return rows


def test_every_stored_value_has_a_measured_family():
    assert TOLERANCES.families[-1].name == CATCH_ALL and TOLERANCES.families[-1].patterns == ("*",)
    assert not values_of(TOLERANCES.families[-1]), "a baseline value has no family with a unit"
    for family in MEASURED:
        assert family.spread is not None and family.matters is not None, family.name
        assert values_of(family), f"family {family.name} matches no stored value"


@pytest.mark.parametrize("family", MEASURED, ids=lambda f: f.name)
@pytest.mark.parametrize("sign", [1.0, -1.0], ids=["up", "down"])
def test_the_measured_spread_passes(family, sign):
    rows = moved(family, family.spread, sign)
    assert rows and all(r.ok for r in rows), [(r.outcome, r.job, r.difference, r.tolerance) for r in rows if not r.ok]


@pytest.mark.parametrize("family", MEASURED, ids=lambda f: f.name)
@pytest.mark.parametrize("sign", [1.0, -1.0], ids=["up", "down"])
def test_a_change_that_matters_fails(family, sign):
    rows = moved(family, family.matters, sign)
    assert rows and not any(r.ok for r in rows), [(r.outcome, r.job, r.baseline) for r in rows if r.ok]
