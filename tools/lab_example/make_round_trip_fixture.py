"""Make tests/lab/fixtures/round_trip_gait.npz: the predictive gait the lab round-trip test walks.

The round trip (tests/lab/test_lab_round_trip.py) synthesises a lab trial from a simulation, runs
it through the lab pipeline and compares joint moments and metabolic costs with the simulation's
own.  A coarse backward-Euler simulation's moments are those of its discrete dynamics, which differ
from the moments of the smooth motion through its points by more than the test's tolerance (at 50
points some 80 % RMS at the hip), so the fixture is solved finely: 200 points, trapezoid scheme,
tracking + effort of the activations (the muscle-state problem's own objective, eq 5.7, so the
simulation's muscle states solve that problem for its own motion), 1.3 m/s, the 1.80 m / 75 kg
reference subject, chained from the shipped reference through 100 points.  About 6 minutes.

Run:  .venv/bin/python tools/lab_example/make_round_trip_fixture.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gaitstudy.model.gait2d import Gait2D
from gaitstudy.model.parameters import ModelParameters
from gaitstudy.model.scaling import scale_body
from gaitstudy.ocp.problem import GaitProblem
from gaitstudy.ocp.solve import solve_gait

OUT = Path(__file__).resolve().parents[2] / "tests" / "lab" / "fixtures" / "round_trip_gait.npz"
HEIGHT_M, MASS_KG, SPEED_M_PER_S = 1.80, 75.0, 1.3


def main() -> None:
    model = Gait2D(ModelParameters(body=scale_body(HEIGHT_M, MASS_KG)))
    solution = "reference"
    for nodes in (100, 200):
        problem = GaitProblem(nodes=nodes, scheme="trapezoid", speed_m_per_s=SPEED_M_PER_S,
                              weights={"tracking": 1.0, "effort": 10.0}, effort_of="activations")
        solution = solve_gait(model, problem, solution)
        print(f"{nodes} points: {solution.status}, {solution.iterations} iterations, "
              f"{solution.wall_time_s:.0f} s, objective {solution.objective:.5f}")
        if not solution.success:
            raise SystemExit("the fixture's solve failed")
    np.savez_compressed(OUT, X=solution.X, U=solution.U, V=solution.V, duration_s=solution.T,
                        speed_m_per_s=SPEED_M_PER_S, height_m=HEIGHT_M, mass_kg=MASS_KG,
                        objective=solution.objective)
    print(f"wrote {OUT} ({OUT.stat().st_size} bytes)")


if __name__ == "__main__":
    main()
