"""Measures of a walk of C simulated intervals (the noisy series of :mod:`gaitstudy.ocp.multicycle`).

Each interval becomes a gait :class:`~gaitstudy.ocp.solution.Solution` in right-first form (an odd
half cycle, in which the left leg does what the right leg did, is mirrored back) and is unfolded to
a whole cycle (``outcomes.full_cycle``); the measures of one interval are then those of a gait cycle,
and the walk's are their mean, SD (ddof 1) and extremes over the intervals.

  swing clearance   the lowest height (m) of the foot's lower contact point (heel or toe) over the
                    middle half of its swing, from toe off to the next heel strike
                    (``outcomes.stance``); the middle half leaves out lift-off and landing, where the
                    height is zero by definition.  Below SCUFF_DEPTH_M a swing counts as a scuff.
  co-contraction    eq 6.34 of vasti and hamstrings over the first 40 % of each side's cycle
                    (``outcomes.cocontraction``), muscle-driven only
  curves            heel and toe heights, joint angles, moments and controls over each side's own
                    cycle (phase 0 = its heel strike) on CURVE_GRID, one curve per interval
A half-cycle interval gives one leg cycle (its unfolded right side); a full cycle gives both sides.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from . import outcomes
from .model import layout
from .ocp.solution import Solution

CURVE_GRID = np.linspace(0.0, 1.0, 101)
#: A swing whose clearance is below -SCUFF_DEPTH_M (m) drags the foot through the ground.
SCUFF_DEPTH_M = 0.001
#: Rows of contact_positions holding the heights of heel and toe, per side.
HEIGHT_ROWS = {"right": (1, 3), "left": (5, 7)}
CURVE_SIGNALS = ("joint_angles", "joint_moments", "controls")


def interval_solutions(template: Solution, cycles: int, X: np.ndarray, U: np.ndarray, durations,
                       signals: dict) -> list[Solution]:
    """One Solution per interval of the series (module docstring); ``template`` gives the fields
    every interval shares (problem of one interval, model, speed, solver figures)."""
    n = X.shape[1] // cycles
    half = template.problem["cycle"] == "half"
    perms = layout.mirror_permutation(X.shape[0] == layout.NQ * 2 + layout.NM * 2)
    out = []
    for c in range(cycles):
        cols = slice(c * n, (c + 1) * n)
        Xc, Uc = X[:, cols].copy(), U[:, cols].copy()
        Xc[0] -= Xc[0, 0]
        sig = {k: np.asarray(v)[:, cols] for k, v in signals.items()}
        if half and c % 2:
            Xc, Uc = Xc[perms["x"]], Uc[perms["u"]]
            sig = {k: outcomes.mirror_signal(k, v, 0.0) for k, v in sig.items()}
        out.append(replace(template, X=Xc, U=Uc, T=float(durations[c]), signals=sig))
    return out


def _sides(sol: Solution) -> tuple:
    return ("right",) if sol.problem["cycle"] == "half" else ("right", "left")


def swing_clearance(cyc: outcomes.Cycle, side: str) -> float:
    """Module docstring; NaN without alternating contact."""
    st = outcomes.stance(cyc, side)
    if st is None:
        return math.nan
    swing = (st.heel_strike_s - st.toe_off_s) % cyc.T
    start, width = st.toe_off_s + 0.25 * swing, 0.5 * swing
    t = cyc.times
    # the piecewise-linear heights reach their lowest at a node inside the window or at its ends
    times = np.concatenate([[start, start + width], t[np.mod(t - start, cyc.T) <= width]])
    heel, toe = (np.interp(times, t, cyc.signals["contact_positions"][r], period=cyc.T) for r in HEIGHT_ROWS[side])
    return float(np.minimum(heel, toe).min())


def side_curve(cyc: outcomes.Cycle, values: np.ndarray, side: str) -> np.ndarray:
    """(rows, len(CURVE_GRID)) of ``values`` over ``side``'s own cycle (left: shifted by half)."""
    shift = 0.5 if side == "left" else 0.0
    return np.vstack([np.interp(CURVE_GRID + shift, cyc.phases, row, period=1.0) for row in np.atleast_2d(values)])


def curves(sols: list[Solution]) -> dict[str, np.ndarray]:
    """Per interval and side: heel and toe height (m), and the side's rows of CURVE_SIGNALS.
    Arrays (intervals, sides, rows, len(CURVE_GRID)); sides as :func:`_sides`."""
    out: dict[str, list] = {}
    for sol in sols:
        cyc = outcomes.full_cycle(sol)
        per_side: dict[str, list] = {}
        for side in _sides(sol):
            heel, toe = (cyc.signals["contact_positions"][r] for r in HEIGHT_ROWS[side])
            per_side.setdefault("heel_height_m", []).append(side_curve(cyc, heel, side))
            per_side.setdefault("toe_height_m", []).append(side_curve(cyc, toe, side))
            for name in CURVE_SIGNALS:
                rows = cyc.signals[name]
                leg = rows.shape[0] // 2
                pick = slice(0, leg) if side == "right" else slice(leg, 2 * leg)
                per_side.setdefault(name, []).append(side_curve(cyc, rows[pick], side))
        for name, value in per_side.items():
            out.setdefault(name, []).append(np.stack(value))
    return {name: np.stack(value) for name, value in out.items()}


def _stats(prefix: str, values) -> dict[str, float]:
    v = np.asarray([x for x in values if not math.isnan(x)], float)
    if v.size == 0:
        return {f"{prefix}_mean": math.nan}
    return {f"{prefix}_mean": float(v.mean()), f"{prefix}_sd": float(v.std(ddof=1)) if v.size > 1 else 0.0,
            f"{prefix}_min": float(v.min()), f"{prefix}_max": float(v.max())}


def walk_outcomes(sols: list[Solution]) -> dict[str, float]:
    """Over the intervals (units in the names):

    swing_clearance_m_{mean,sd,min,max}   all swings pooled (per side too for full cycles:
                                          swing_clearance_{r,l}_m_*)
    scuff_fraction                        fraction of swings with clearance < -SCUFF_DEPTH_M
    missing_contact_fraction              fraction of (interval, side) without alternating contact
    cycle_duration_s_{mean,sd,...}        T_c of the intervals
    cocontraction_vas_ham_{r,l}_pct_{mean,sd,min,max}   muscle-driven only
    """
    swings: dict[str, list] = {side: [] for side in layout.SIDES}
    cocontraction: dict[str, list] = {}
    for sol in sols:
        cyc = outcomes.full_cycle(sol)
        for side in _sides(sol):
            swings[side].append(swing_clearance(cyc, side))
        for key, value in outcomes.cocontraction(cyc).items():
            cocontraction.setdefault(key, []).append(value)
    pooled = [v for side in layout.SIDES for v in swings[side]]
    found = [v for v in pooled if not math.isnan(v)]
    out = _stats("swing_clearance_m", pooled)
    out["scuff_fraction"] = float(np.mean([v < -SCUFF_DEPTH_M for v in found])) if found else math.nan
    out["missing_contact_fraction"] = float(np.mean([math.isnan(v) for v in pooled]))
    if len(_sides(sols[0])) == 2:
        for side in layout.SIDES:
            out.update(_stats(f"swing_clearance_{side[0]}_m", swings[side]))
    out.update(_stats("cycle_duration_s", [s.T for s in sols]))
    for key, values in cocontraction.items():
        out.update(_stats(key, values))
    return out
