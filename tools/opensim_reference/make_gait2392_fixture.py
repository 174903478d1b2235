"""Reference fixture from OpenSim: joint centres of the Gait2392 subject posed by its IK result.

Run with the Python of the separate OpenSim virtual environment (see README.md beside this file),
never with the project's own environment: OpenSim and CasADi cannot share a process, so this
script imports neither casadi nor gaitstudy.

    /root/.venvs/opensim/bin/python tools/opensim_reference/make_gait2392_fixture.py [MODEL] [IK] [OUT]

For every ``--every``-th frame of the inverse-kinematics .mot (and its last frame) it sets every
coordinate of the model from the file (degrees to radians for rotational coordinates when the file
says ``inDegrees=yes``; coordinates the file lacks keep their default value), realizes position and
records the ground-frame origins of the leg bodies (Body.getPositionInGround).  The result is
written with np.savez_compressed; see README.md for the keys.
"""
from __future__ import annotations

import argparse
import datetime as _dt
import hashlib
import json
import sys
from pathlib import Path

import numpy as np
import opensim as osim

REPO_ROOT = Path(__file__).resolve().parents[2]
DATA = Path("/work/shared/models/gait2392_walk")
DEFAULT_MODEL = DATA / "subject01.osim"
DEFAULT_IK = DATA / "subject01_walk1_ik.mot"
DEFAULT_OUT = REPO_ROOT / "tests" / "lab" / "fixtures" / "gait2392_joint_centres.npz"
BODIES = ("femur_r", "tibia_r", "talus_r", "toes_r", "femur_l", "tibia_l", "talus_l", "toes_l")
ROTATIONAL = 1  # Coordinate::MotionType


def log(msg: str) -> None:
    print(msg, flush=True)


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("model", nargs="?", type=Path, default=DEFAULT_MODEL)
    ap.add_argument("ik", nargs="?", type=Path, default=DEFAULT_IK)
    ap.add_argument("out", nargs="?", type=Path, default=DEFAULT_OUT,
                    help="output .npz (relative paths are taken from the repository root)")
    ap.add_argument("--every", type=int, default=10, help="keep every n-th frame (and the last)")
    args = ap.parse_args(argv)
    out = args.out if args.out.is_absolute() else REPO_ROOT / args.out
    osim.Logger.setLevelString("error")  # the model's mesh files are absent: silence the warnings

    model = osim.Model(str(args.model))
    cs = model.getCoordinateSet()
    # Set the file's values exactly: no coordinate may be locked or clamped (gaitstudy's
    # kinematics poses the model by the values as given).
    for i in range(cs.getSize()):
        cs.get(i).set_locked(False)
        cs.get(i).set_clamped(False)
        cs.get(i).set_prescribed(False)
    state = model.initSystem()
    if model.getConstraintSet().getSize() != 0:
        raise RuntimeError("model has constraints; the fixture assumes none")

    table = osim.TimeSeriesTable(str(args.ik))
    in_degrees = (table.hasTableMetaDataKey("inDegrees")
                  and table.getTableMetaDataString("inDegrees").strip().lower() == "yes")
    times_all = np.array(table.getIndependentColumn())
    labels = list(table.getColumnLabels())
    n = len(times_all)
    rows = sorted(set(range(0, n, args.every)) | {n - 1})

    coords = [cs.get(i) for i in range(cs.getSize())]
    from_file, defaults = [], []
    columns = {}
    for c in coords:
        if c.getName() in labels:
            v = table.getDependentColumn(c.getName()).to_numpy().copy()
            if in_degrees and int(c.getMotionType()) == ROTATIONAL:
                v = np.radians(v)
            columns[c.getName()] = v
            from_file.append(c.getName())
        else:
            defaults.append(c.getName())

    bs = model.getBodySet()
    bodies = [bs.get(name) for name in BODIES]
    positions = np.empty((len(rows), len(bodies), 3))
    max_set_err = 0.0
    for k, r in enumerate(rows):
        for c in coords:
            value = columns[c.getName()][r] if c.getName() in columns else c.getDefaultValue()
            c.setValue(state, float(value), False)
        model.realizePosition(state)
        for c in coords:
            want = columns[c.getName()][r] if c.getName() in columns else c.getDefaultValue()
            max_set_err = max(max_set_err, abs(c.getValue(state) - want))
        for b, body in enumerate(bodies):
            positions[k, b] = body.getPositionInGround(state).to_numpy()
    log(f"{len(rows)} of {n} frames, {len(from_file)} coordinates from the file, defaults for "
        f"{defaults or 'none'}; max |getValue - set value| {max_set_err:.1e}")
    if max_set_err > 1e-12:
        raise RuntimeError("a coordinate did not take the value it was given")

    metadata = {
        "opensim_version_and_date": osim.GetVersionAndDate(),
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "model_file": str(args.model),
        "model_sha256": sha256(args.model),
        "ik_file": str(args.ik),
        "ik_sha256": sha256(args.ik),
        "ik_in_degrees": in_degrees,
        "frames": f"every {args.every}th frame of the IK file and its last ({len(rows)} of {n})",
        "coordinates_from_file": from_file,
        "coordinates_at_default": defaults,
        "setup_steps": ["Coordinate.set_locked/set_clamped/set_prescribed(False) on every coordinate",
                        "Coordinate.setValue(state, value, enforceConstraints=False); "
                        "Model.realizePosition"],
        "max_abs_coordinate_setting_error": max_set_err,
        "definition": "positions[k, b] = BodySet[body_names[b]].getPositionInGround(state at "
                      "times[k]) (m), ground frame",
        "date_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
    }
    out.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(
        out,
        times=times_all[rows],
        frame_index=np.array(rows, dtype=np.int64),
        body_names=np.array(BODIES),
        positions=positions,
        opensim_version=np.array(osim.__version__),
        metadata=np.array(json.dumps(metadata, indent=1)),
    )
    log(f"wrote {out} ({out.stat().st_size / 1e3:.1f} kB)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
