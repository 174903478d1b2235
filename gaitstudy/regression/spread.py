"""Run-to-run spread per outcome family: how far repeated runs of the same studies fall apart.

  python -m gaitstudy.regression.spread --tolerances baselines/tolerances.yaml ROOT ROOT ...

Each ROOT is an output root holding study folders (``gaitstudy run STUDY --out ROOT``), e.g. one per
thread count, scheduler or initial guess; the first may instead be a folder of baseline files
(``baselines/``, ``<study>.json``), so runs here are compared with the machine the baselines were
recorded on.  Jobs are matched by study name and (condition, subject) (so a run from another
initial guess, whose spec hashes differ, still compares); every value is compared with the first
ROOT.  Printed per family: the number of values, the largest absolute and
relative difference, the largest difference as a fraction of the family's tolerance, and the
value where that fraction is largest.  Comparing a run with a deliberately changed model the same
way gives the effect that the tolerances must stay well below.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from .baseline import as_float, current_from_results, load_results, read_baseline
from .compare import job_label
from .tolerances import Tolerances, load_tolerances


def spread(roots: list[Path], tolerances: Tolerances, by_study: bool = False) -> dict:
    """{family: {values, max_abs, max_rel, max_fraction, worst, state_changes}} over ``roots``
    (keys 'study/family' with ``by_study``)."""
    first = Path(roots[0])
    out: dict = {}
    for folder in sorted(p for p in first.iterdir() if (p / "study.json").exists() or p.suffix == ".json"):
        study = folder.stem if folder.suffix == ".json" else folder.name
        runs = [read_baseline(folder) if folder.suffix == ".json" else
                current_from_results(load_results(folder))]
        runs += [current_from_results(load_results(Path(r) / study)) for r in roots[1:]]
        keyed = [{(j["condition"], j["subject"]): j for j in run["jobs"].values()} for run in runs]
        for key, base in keyed[0].items():
            for other in keyed[1:]:
                _add_job(out, f"{study}:{job_label(base)}", base, other.get(key), tolerances,
                         f"{study}/" if by_study else "")
    return out


def _add_job(out: dict, label: str, a: dict, b: dict | None, tolerances: Tolerances, prefix: str) -> None:
    if b is None or a["success"] != b["success"] or a["status"] != b["status"]:
        fam = out.setdefault(f"{prefix}solver status", _empty())
        fam["state_changes"].append(f"{label}: {a['status']} -> {None if b is None else b['status']}")
        return
    for name in a["values"].keys() & b["values"].keys():
        x, y = as_float(a["values"][name]), as_float(b["values"][name])
        if isinstance(x, str) or isinstance(y, str) or not (math.isfinite(x) and math.isfinite(y)):
            continue
        family = tolerances.family(name)
        fam = out.setdefault(prefix + family.name, _empty())
        diff = abs(y - x)
        fraction = diff / family.allowed(x) if family.allowed(x) > 0 else math.inf if diff else 0.0
        fam["values"] += 1
        fam["max_abs"] = max(fam["max_abs"], diff)
        if x != 0:
            fam["max_rel"] = max(fam["max_rel"], diff / abs(x))
        if fraction > fam["max_fraction"] or fam["worst"] is None:
            fam["max_fraction"], fam["worst"] = fraction, f"{label} {name} ({x:.6g} -> {y:.6g})"


def _empty() -> dict:
    return {"values": 0, "max_abs": 0.0, "max_rel": 0.0, "max_fraction": 0.0, "worst": None, "state_changes": []}


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("roots", nargs="+", type=Path, help="output roots (the first is the reference)")
    parser.add_argument("--tolerances", type=Path, default=Path("baselines/tolerances.yaml"))
    parser.add_argument("--by-study", action="store_true", help="one line per study and family")
    args = parser.parse_args(argv)
    if len(args.roots) < 2:
        parser.error("give at least two output roots")
    table = spread(args.roots, load_tolerances(args.tolerances), args.by_study)
    print(f"{'family':32s} {'values':>6s} {'max abs':>10s} {'max rel':>10s} {'of tol':>7s}  worst")
    for name, fam in table.items():
        print(f"{name:32s} {fam['values']:6d} {fam['max_abs']:10.3g} {fam['max_rel']:10.3g} "
              f"{fam['max_fraction']:7.3f}  {fam['worst'] or ''}")
        for change in fam["state_changes"]:
            print(f"{'':32s} status changed: {change}")


if __name__ == "__main__":
    main()
