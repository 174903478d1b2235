"""Calculated against measured metabolic cost (dissertation 5.2.3): Table V and figures 29-31.

Input ``costs``: one row per (subject, trial, model, joint) with the columns COLUMNS.  ``joint`` is
hip, knee, ankle or total; ``calculated_j_per_kg_m`` is the model's cost (eq 5.1) of that joint
group; ``measured_j_per_kg_m`` (eq 5.12) is the same on every row of a trial, NaN when the gas
measurement of the trial is missing.  Every (subject, trial type) has one trial.  Costs in J/(kg m).

Table V (``table_v``, per model, ``total`` rows, trials with a measurement): the repeated-measures
correlation (report.rmcorr; r, 95 % CI, p, dof) of measured (y) on calculated (x) cost.  ``slope``
is the dissertation's: measured J/(kg m) per calculated J/(kg m) -- its Table V slopes are all > 1
while model Houdijk spans half the measured range and Minetti overestimates the downhill trials
most, which only this direction fits; ``slope_calculated_on_measured`` is the other regression
(calculated on measured; r is the same).  The error columns are over the trials:
mean (measured - calculated) and RMS sqrt(mean((measured - calculated)^2)).  n_missing: total rows
without a measured (or calculated) cost, left out.

Figure data: ``calculated_by_trial_type`` / ``measured_by_trial_type`` (figure 29: mean and SD
(ddof 1) over subjects), ``difference_by_trial_type`` (figure 30: mean measured - calculated over
subjects, 95 % CI mean -/+ t_{0.975, n-1} SD / sqrt(n), NaN for n < 2), ``rmcorr_points`` (figure
31: each trial with its ANCOVA fitted measured cost, intercept_subject + slope calculated).
Trial types are ordered by incline, then speed.  Files are written atomically (temporary file,
then os.replace: runner.store.write_atomic).
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats

from ..metabolic_names import MODELS
from ..runner.store import write_atomic
from .figures import DPI, _new_figure
from .rmcorr import rmcorr
from .tables import markdown

JOINTS = ("hip", "knee", "ankle")
TOTAL = "total"
CALCULATED, MEASURED = "calculated_j_per_kg_m", "measured_j_per_kg_m"
COLUMNS = ("subject", "trial", "trial_type", "speed_m_per_s", "incline_pct", "model", "joint", CALCULATED, MEASURED)
TYPE_COLUMNS = ["trial_type", "speed_m_per_s", "incline_pct"]
UNIT = "J/(kg m)"
PANEL = (3.2, 2.8)  # inches per panel
PANEL_COLUMNS = 4


def _check(costs: pd.DataFrame) -> None:
    """ValueError for a missing column, an unknown model or joint, a repeated row, or a trial (trial
    type) whose measured cost (speed, incline) is not the same on all its rows."""
    missing = [c for c in COLUMNS if c not in costs]
    if missing:
        raise ValueError(f"costs: missing columns {missing}")
    for column, allowed in (("model", MODELS), ("joint", JOINTS + (TOTAL,))):
        unknown = sorted(set(costs[column]) - set(allowed))
        if unknown:
            raise ValueError(f"costs: unknown {column} {unknown}; expected {list(allowed)}")
    for key in (["subject", "trial", "model", "joint"], ["subject", "trial_type", "model", "joint"]):
        repeated = costs.duplicated(key)
        if repeated.any():
            raise ValueError(f"costs: {int(repeated.sum())} repeated rows of ({', '.join(key)}), first "
                             f"{tuple(costs.loc[repeated, key].iloc[0])}")
    for key, column in ((["subject", "trial"], MEASURED), (["trial_type"], "speed_m_per_s"),
                        (["trial_type"], "incline_pct")):
        varying = costs.groupby(key)[column].nunique(dropna=False) > 1
        if varying.any():
            raise ValueError(f"costs: {column} differs between the rows of {key[-1]} {varying.idxmax()}")


def _models(costs: pd.DataFrame) -> list[str]:
    present = set(costs["model"])
    return [m for m in MODELS if m in present]


def _trial_types(costs: pd.DataFrame) -> pd.DataFrame:
    """trial_type, speed, incline: one row per trial type, by incline, then speed."""
    types = costs[TYPE_COLUMNS].drop_duplicates("trial_type")
    return types.sort_values(["incline_pct", "speed_m_per_s"]).reset_index(drop=True)


def _ordered(df: pd.DataFrame, costs: pd.DataFrame, by: list[str]) -> pd.DataFrame:
    """``df`` sorted by model (MODELS order), trial type (_trial_types order), then the ``by`` columns."""
    keys = pd.DataFrame({"model": df["model"].map(MODELS.index),
                         "type": df["trial_type"].map({t: k for k, t in enumerate(_trial_types(costs)["trial_type"])})})
    keys[by] = df[by]
    return df.loc[keys.sort_values(["model", "type", *by]).index].reset_index(drop=True)


def _totals(costs: pd.DataFrame) -> pd.DataFrame:
    return costs[costs["joint"] == TOTAL]


def _fit(rows: pd.DataFrame, model: str, x: str, y: str):
    try:
        return rmcorr(rows, "subject", x, y)
    except ValueError as err:
        raise ValueError(f"model {model}: {err}") from None


def table_v(costs: pd.DataFrame) -> pd.DataFrame:
    """Per model: r, ci_low, ci_high, slope (measured on calculated), slope_calculated_on_measured, p,
    dof, n, n_subjects, n_missing, mean_error and rms_error (measured - calculated, J/(kg m))."""
    _check(costs)
    totals, rows = _totals(costs), []
    for model in _models(costs):
        mine = totals[totals["model"] == model]
        fit = _fit(mine, model, CALCULATED, MEASURED)
        inverse = _fit(mine, model, MEASURED, CALCULATED)
        error = (mine[MEASURED] - mine[CALCULATED]).dropna().to_numpy(float)
        rows.append({"model": model, "r": fit.r, "ci_low": fit.ci_low, "ci_high": fit.ci_high, "slope": fit.slope,
                     "slope_calculated_on_measured": inverse.slope, "p": fit.p, "dof": fit.dof, "n": fit.n,
                     "n_subjects": fit.n_subjects, "n_missing": fit.n_dropped,
                     "mean_error_j_per_kg_m": float(error.mean()),
                     "rms_error_j_per_kg_m": float(np.sqrt(np.mean(error ** 2)))})
    return pd.DataFrame(rows)


def calculated_by_trial_type(costs: pd.DataFrame) -> pd.DataFrame:
    """Figure 29: per model, trial type and joint (hip, knee, ankle, total) the number of subjects n,
    mean and SD (ddof 1) of the calculated cost."""
    _check(costs)
    keys = ["model", *TYPE_COLUMNS, "joint"]
    out = costs.groupby(keys, sort=False)[CALCULATED].agg(n="count", mean_j_per_kg_m="mean", sd_j_per_kg_m="std")
    return _ordered(out.reset_index(), costs, ["joint"])


def _trials(costs: pd.DataFrame) -> pd.DataFrame:
    """One row per (subject, trial) with its trial type and measured cost."""
    return costs.drop_duplicates(["subject", "trial"])[["subject", "trial", *TYPE_COLUMNS, MEASURED]]


def measured_by_trial_type(costs: pd.DataFrame) -> pd.DataFrame:
    """Figure 29, measured panel: per trial type n (trials measured), n_missing, mean and SD (ddof 1)."""
    _check(costs)
    grouped = _trials(costs).groupby("trial_type")[MEASURED]
    out = _trial_types(costs)
    out["n"] = out["trial_type"].map(grouped.count())
    out["n_missing"] = out["trial_type"].map(grouped.size()) - out["n"]
    out["mean_j_per_kg_m"] = out["trial_type"].map(grouped.mean())
    out["sd_j_per_kg_m"] = out["trial_type"].map(grouped.std())
    return out


def difference_by_trial_type(costs: pd.DataFrame) -> pd.DataFrame:
    """Figure 30: per model and trial type, over subjects, the measured - calculated total cost: n,
    mean, SD (ddof 1) and the 95 % CI mean -/+ t_{0.975, n-1} SD / sqrt(n) (NaN for n < 2)."""
    _check(costs)
    totals = _totals(costs).assign(difference=lambda d: d[MEASURED] - d[CALCULATED])
    out = totals.groupby(["model", *TYPE_COLUMNS], sort=False)["difference"].agg(
        n="count", mean_difference_j_per_kg_m="mean", sd_j_per_kg_m="std").reset_index()
    n = out["n"].to_numpy(float)
    with np.errstate(invalid="ignore", divide="ignore"):
        half = stats.t.ppf(0.975, n - 1) * out["sd_j_per_kg_m"].to_numpy(float) / np.sqrt(n)
    out["ci_low"] = out["mean_difference_j_per_kg_m"] - half
    out["ci_high"] = out["mean_difference_j_per_kg_m"] + half
    return _ordered(out, costs, [])


def rmcorr_points(costs: pd.DataFrame) -> pd.DataFrame:
    """Figure 31: the trials of each model's correlation (total rows with a measurement): subject,
    trial, calculated, measured and fitted_j_per_kg_m = intercept_subject + slope calculated."""
    _check(costs)
    totals, parts = _totals(costs).dropna(subset=[CALCULATED, MEASURED]), []
    for model in _models(costs):
        mine = totals[totals["model"] == model]
        fit = _fit(mine, model, CALCULATED, MEASURED)
        fitted = [fit.line(s, x) for s, x in zip(mine["subject"], mine[CALCULATED])]
        parts.append(mine[["model", "subject", "trial", *TYPE_COLUMNS, CALCULATED, MEASURED]]
                     .assign(fitted_j_per_kg_m=fitted))
    return _ordered(pd.concat(parts, ignore_index=True), costs, ["subject"])


# ---------------------------------------------------------------------------
# figures
# ---------------------------------------------------------------------------


def _panels(count: int):
    ncols = min(PANEL_COLUMNS, count)
    nrows = -(-count // ncols)
    fig = _new_figure((PANEL[0] * ncols, PANEL[1] * nrows + 0.4))
    axes = fig.subplots(nrows, ncols, squeeze=False, sharey=True).ravel()
    for ax in axes[count:]:
        ax.set_visible(False)
    return fig, axes[:count]


def _save(fig, path: Path) -> Path:
    path = Path(path)
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=DPI)
    write_atomic(path, buffer.getvalue())
    return path


def _bar_positions(types: pd.DataFrame) -> np.ndarray:
    """x of each trial type's bar: consecutive within an incline, a half-bar gap between inclines."""
    group = pd.factorize(types["incline_pct"])[0]
    return np.arange(len(types)) + 0.5 * group


def _incline_ticks(ax, types: pd.DataFrame, x: np.ndarray) -> None:
    centres = pd.Series(x).groupby(types["incline_pct"].to_numpy(), sort=False).mean()
    ax.set_xticks(centres.to_numpy(), [f"{incline:g} %" for incline in centres.index], fontsize="small")


def _speed_labels(ax, x: np.ndarray, top: np.ndarray, types: pd.DataFrame) -> None:
    for xi, yi, speed in zip(x, top, types["speed_m_per_s"]):
        if np.isfinite(yi):
            ax.annotate(f"{speed:g}", (xi, max(yi, 0.0)), xytext=(0, 2), textcoords="offset points",
                        ha="center", va="bottom", fontsize="x-small")


def figure_29(costs: pd.DataFrame, path: Path) -> Path:
    """Per model the mean calculated cost per trial type, hip, knee and ankle stacked, the speed
    (m/s) above each bar, bars grouped by incline; last panel the measured cost, mean ± SD."""
    calculated, measured = calculated_by_trial_type(costs), measured_by_trial_type(costs)
    types, models = _trial_types(costs), _models(costs)
    x = _bar_positions(types)
    fig, axes = _panels(len(models) + 1)
    for ax, model in zip(axes, models):
        mine = calculated[calculated["model"] == model]
        bottom = np.zeros(len(types))
        for k, joint in enumerate(JOINTS):
            height = (types["trial_type"].map(mine[mine["joint"] == joint].set_index("trial_type")["mean_j_per_kg_m"])
                      .fillna(0.0).to_numpy(float))
            ax.bar(x, height, 0.9, bottom=bottom, color=f"C{k}", label=joint)
            bottom = bottom + height
        _speed_labels(ax, x, bottom, types)
        ax.set_title(model, fontsize="small")
    mean, sd = measured["mean_j_per_kg_m"].to_numpy(float), measured["sd_j_per_kg_m"].fillna(0.0).to_numpy(float)
    axes[-1].bar(x, mean, 0.9, yerr=sd, color="0.6", ecolor="0.2", capsize=3)
    _speed_labels(axes[-1], x, mean + sd, types)
    axes[-1].set_title("measured (mean ± SD)", fontsize="small")
    axes[0].legend(fontsize="x-small", loc="upper left")
    for k, ax in enumerate(axes):
        _incline_ticks(ax, types, x)
        ax.margins(y=0.12)
        ax.grid(True, axis="y", linewidth=0.3)
        if k % PANEL_COLUMNS == 0:
            ax.set_ylabel(f"cost ({UNIT})", fontsize="small")
    return _save(fig, path)


def figure_30(costs: pd.DataFrame, path: Path) -> Path:
    """Per model the mean measured - calculated cost per trial type with its 95 % CI, a zero line."""
    differences, types, models = difference_by_trial_type(costs), _trial_types(costs), _models(costs)
    x = _bar_positions(types)
    fig, axes = _panels(len(models))
    for k, (ax, model) in enumerate(zip(axes, models)):
        mine = differences[differences["model"] == model].set_index("trial_type").reindex(types["trial_type"])
        mean = mine["mean_difference_j_per_kg_m"].to_numpy(float)
        error = np.vstack([mean - mine["ci_low"].to_numpy(float), mine["ci_high"].to_numpy(float) - mean])
        ax.axhline(0.0, color="0.3", linewidth=0.8)
        ax.errorbar(x, mean, yerr=np.nan_to_num(error), fmt="o", color="C0", ecolor="0.3", capsize=3, markersize=4)
        _speed_labels(ax, x, np.nanmax(np.vstack([mean, mean + error[1]]), axis=0), types)
        _incline_ticks(ax, types, x)
        ax.margins(y=0.12)
        ax.set_title(model, fontsize="small")
        ax.grid(True, axis="y", linewidth=0.3)
        if k % PANEL_COLUMNS == 0:
            ax.set_ylabel(f"measured − calculated ({UNIT})", fontsize="small")
    return _save(fig, path)


def figure_31(costs: pd.DataFrame, path: Path) -> Path:
    """Per model measured (y) against calculated (x) cost, one colour per subject (legend in the first
    panel), each subject's rmcorr line (common slope) over its range of calculated cost; r and slope
    annotated."""
    points, table = rmcorr_points(costs), table_v(costs).set_index("model")
    subjects = list(dict.fromkeys(points["subject"]))
    fig, axes = _panels(len(table))
    for k, (ax, model) in enumerate(zip(axes, table.index)):
        mine = points[points["model"] == model]
        for s, trials in mine.groupby("subject", sort=False):
            colour = f"C{subjects.index(s) % 10}"
            marker = "os^"[subjects.index(s) // 10 % 3]
            ax.plot(trials[CALCULATED], trials[MEASURED], marker, color=colour, markersize=4, linestyle="none",
                    label=str(s))
            ends = trials.iloc[[int(np.argmin(trials[CALCULATED])), int(np.argmax(trials[CALCULATED]))]]
            ax.plot(ends[CALCULATED], ends["fitted_j_per_kg_m"], color=colour, linewidth=1)
        row = table.loc[model]
        ax.text(0.04, 0.96, f"r = {row['r']:.2f}\nslope = {row['slope']:.2f}", transform=ax.transAxes,
                ha="left", va="top", fontsize="x-small")
        ax.set_title(model, fontsize="small")
        ax.set_xlabel(f"calculated ({UNIT})", fontsize="small")
        ax.tick_params(labelleft=True)
        if k % PANEL_COLUMNS == 0:
            ax.set_ylabel(f"measured ({UNIT})", fontsize="small")
    axes[0].legend(fontsize="xx-small", loc="lower right", ncols=2, title="subject", title_fontsize="xx-small")
    return _save(fig, path)


# ---------------------------------------------------------------------------
# writing
# ---------------------------------------------------------------------------


def _write_csv(df: pd.DataFrame, path: Path) -> Path:
    """``df`` as CSV at full precision, written atomically."""
    write_atomic(path, df.to_csv(index=False))
    return path


def write_table_v(costs: pd.DataFrame, folder: Path) -> tuple[Path, Path]:
    """Table V as ``table_v.csv`` (full precision) and ``table_v.md`` (pipe table, 4 significant
    digits), each written atomically."""
    folder, table = Path(folder), table_v(costs)
    md_path = folder / "table_v.md"
    csv_path = _write_csv(table, folder / "table_v.csv")
    write_atomic(md_path, markdown(table) + "\n")
    return csv_path, md_path


def write_report(costs: pd.DataFrame, folder: Path) -> list[Path]:
    """Table V (csv, md), the figure data (figure_29_calculated.csv, figure_29_measured.csv,
    figure_30_differences.csv, figure_31_points.csv) and figure_29/30/31.png in ``folder``; returns
    their paths.  Each file is written atomically."""
    folder = Path(folder)
    paths = list(write_table_v(costs, folder))
    data = (("figure_29_calculated", calculated_by_trial_type), ("figure_29_measured", measured_by_trial_type),
            ("figure_30_differences", difference_by_trial_type), ("figure_31_points", rmcorr_points))
    for stem, table in data:
        paths.append(_write_csv(table(costs), folder / f"{stem}.csv"))
    for stem, figure in (("figure_29", figure_29), ("figure_30", figure_30), ("figure_31", figure_31)):
        paths.append(figure(costs, folder / f"{stem}.png"))
    return paths
