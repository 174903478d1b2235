"""Make the shipped 3D able-bodied solutions the gait3d task starts from (start.guess, REFERENCE_SOLUTIONS
in gaitstudy/tasks/gait3d.py):

  .venv/bin/python tools/gait3d_reference/make_reference_solution.py reference|reference_20 [OUT]

Each is the gait3d task (its defaults: eq 4.14's weights, the unscaled model, 1 m/s, backward Euler,
IPOPT tol 1e-4) from the 3D reference data on OPTIONS[name]:
  reference     8 points, eq 4.4-4.5's friction velocity v0 = 0.1 m/s, the point blocks in CasADi's
                virtual machine (gaitstudy/data/reference_gait3d.npz);
  reference_20  20 points, v0 down the friction continuation 0.1 -> 0.03 -> 0.01 -> 0.003 -> 1e-3 m/s,
                compiled point blocks (gaitstudy/data/reference_gait3d_20.npz).
The file is the job's trajectory.npz (a `Solution.save` file).  Why they are shipped: a cold solve from
the reference data follows a path that differs between machines (measured at 8 points: 265-291
iterations and objectives 0.842-0.845 under other BLAS kernels and libm variants, 3000 iterations
without converging under one) and, at 20 points, between bodies (one virtual subject's v0 0.01 m/s step
did not converge in 3000 iterations); a warm solve from a solution does neither, so the 3D regression
study and the alignment studies' able-bodied jobs start here.
"""

from __future__ import annotations

import sys
from pathlib import Path

from gaitstudy.tasks.gait3d import REFERENCE_SOLUTIONS, solve

OPTIONS = {
    "reference": {"model": {"friction_velocity_m_per_s": 0.1}, "problem": {"nodes": 8, "speed_m_per_s": 1.0},
                  "start": {"friction_velocities_m_per_s": []}, "solver": {"tol": 1e-4, "compile": False}},
    "reference_20": {"model": {"friction_velocity_m_per_s": 1e-3},
                     "problem": {"nodes": 20, "speed_m_per_s": 1.0},
                     "start": {"friction_velocities_m_per_s": [0.1, 0.03, 0.01, 0.003]},
                     "solver": {"tol": 1e-4, "compile": True}},
}


def main(name: str, out: Path | None = None) -> None:
    out = REFERENCE_SOLUTIONS[name] if out is None else out
    result = solve(OPTIONS[name], 0, None)
    if not result.success:
        raise SystemExit(f"the solve failed: {result.status}")
    result.save(out)
    steps = ", ".join(f"v0 {s['friction_velocity_m_per_s']:g}: {s['iterations']} it"
                      for s in result.attempts[0]["chain"])
    print(f"{out}: {result.status}, {result.iterations} iterations ({steps}), objective {result.objective:.6g}")


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3) or sys.argv[1] not in OPTIONS:
        raise SystemExit(__doc__)
    main(sys.argv[1], Path(sys.argv[2]) if len(sys.argv) == 3 else None)
