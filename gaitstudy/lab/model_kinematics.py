"""Joint centres from an inverse-kinematics result and the OpenSim model it was made with.

A lab that has OpenSim's inverse kinematics (a .mot of coordinates over time) has joint angles but
no joint-centre markers; Winter's method needs the centres.  They are the body origins of the model
(read by ``gaitstudy.model.osim.reader.read_osim(path, forces=False)``) posed by the coordinates of
each frame (``gaitstudy.model.osim.kinematics``, OpenSim's own kinematics): per side the hip (femur
origin), knee (tibia origin), ankle (talus origin) and toe (toes origin, the metatarsophalangeal
joint), in the ground frame (m).  Coordinates the file does not hold keep the model's default values;
rotational coordinates are converted from degrees when the file says ``inDegrees=yes``.
"""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np
import pandas as pd

from ..model.osim import kinematics
from ..model.osim.reader import OsimFileError, read_osim
from .errors import LabDataError

#: Planar landmark -> body of a Gait2392-type model whose origin is that joint centre ({s}: r or l).
JOINT_BODIES = {"hip": "femur_{s}", "knee": "tibia_{s}", "ankle": "talus_{s}", "toe": "toes_{s}"}


def joint_centres(model_path: str | Path, coordinates: pd.DataFrame, side: str) -> dict[str, np.ndarray]:
    """Landmark -> (n, 3) ground-frame positions (m) of JOINT_BODIES for ``side`` ('r' or 'l') over
    the frames of ``coordinates`` (read_sto of an IK .mot: a time column, coordinate columns)."""
    return sides_joint_centres(model_path, coordinates, (side,))[side]


def sides_joint_centres(model_path: str | Path, coordinates: pd.DataFrame,
                        sides: tuple[str, ...]) -> dict[str, dict[str, np.ndarray]]:
    """:func:`joint_centres` of several sides, {side: {landmark: (n, 3)}}, reading the model once."""
    try:
        model = read_osim(model_path, forces=False)
    except OsimFileError as exc:
        raise LabDataError(model_path, "model", str(exc)) from None
    bodies = {(side, name): body.format(s=side) for side in sides for name, body in JOINT_BODIES.items()}
    known = {b.name for b in model.bodies}
    for (side, landmark), body in bodies.items():
        if body not in known:
            raise LabDataError(model_path, "model", f"no body {body!r} (the {landmark} centre of side "
                                                    f"{side!r}) in the model")
    coords = model.coordinates()
    in_degrees = bool(coordinates.attrs.get("in_degrees", False))
    columns = []
    for c in coords:
        if c.name in coordinates.columns:
            values = coordinates[c.name].to_numpy(dtype=float)
            columns.append(np.radians(values) if in_degrees and c.motion == "rotational" else values)
        else:
            columns.append(np.full(len(coordinates), float(c.default)))
    q = ca.SX.sym("q", len(coords))
    poses = kinematics.body_poses(model, q)
    origins = ca.Function("origins", [q], [ca.horzcat(*[poses[b][1] for b in bodies.values()])])
    frames = np.asarray(origins.map(len(coordinates))(np.vstack(columns)))  # (3, bodies x frames)
    per_frame = frames.reshape(3, len(bodies), len(coordinates), order="F")
    out: dict[str, dict[str, np.ndarray]] = {side: {} for side in sides}
    for k, (side, landmark) in enumerate(bodies):
        out[side][landmark] = per_frame[:, k, :].T
    return out
