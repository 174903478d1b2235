"""Make gaitstudy/data/reference_gait3d.npz: a 3D able-bodied gait solution to start from (gait3d's
start.guess 'reference').

  .venv/bin/python tools/gait3d_reference/make_reference_solution.py [OUT]

The gait3d task (its defaults: eq 4.14's weights, the unscaled model) on OPTIONS below: a full cycle on
8 points at 1 m/s with eq 4.4-4.5's friction velocity v0 = 0.1 m/s, from the 3D reference data, IPOPT
tol 1e-4, the point blocks in CasADi's virtual machine.  The file is the job's trajectory.npz (a
`Solution.save` file).  Why it is shipped: a cold solve from the reference data follows a path that
differs between machines (measured: 265-291 iterations and objectives 0.842-0.845 under other BLAS
kernels and libm variants, and 3000 iterations without converging under one), a warm solve from a
solution does not; so the 3D regression study starts here.
"""

from __future__ import annotations

import sys
from pathlib import Path

from gaitstudy.tasks.gait3d import solve

OPTIONS = {"model": {"friction_velocity_m_per_s": 0.1}, "problem": {"nodes": 8, "speed_m_per_s": 1.0},
           "start": {"friction_velocities_m_per_s": []}, "solver": {"tol": 1e-4, "compile": False}}
DEFAULT_OUT = Path(__file__).resolve().parents[2] / "gaitstudy" / "data" / "reference_gait3d.npz"


def main(out: Path = DEFAULT_OUT) -> None:
    result = solve(OPTIONS, 0, None)
    if not result.success:
        raise SystemExit(f"the solve failed: {result.status}")
    result.save(out)
    print(f"{out}: {result.status}, {result.iterations} iterations, objective {result.objective:.6g}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else DEFAULT_OUT)
