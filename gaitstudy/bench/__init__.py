"""Named benchmarks (``gaitstudy bench NAME``): each returns rows of figures that are printed and saved."""

from __future__ import annotations

from . import gait, gait3d, lab, model, runner, stochastic

BENCHMARKS = {"model": model.run, "gait": gait.run, "runner": runner.run, "stochastic": stochastic.run,
              "lab": lab.run, "gait3d": gait3d.run}
