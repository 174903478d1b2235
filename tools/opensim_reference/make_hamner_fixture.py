"""Reference fixture from OpenSim for the Hamner 2010 full-body model.

Run with the Python of the separate OpenSim virtual environment (see README.md beside this file),
never with the project's own environment: OpenSim and CasADi cannot share a process, so this
script imports neither casadi nor gaitstudy.

    /root/.venvs/opensim/bin/python tools/opensim_reference/make_hamner_fixture.py [MODEL] [OUT]

It samples random states (q, qd, qdd) with a fixed seed and writes, in coordinate order
(model.getCoordinateSet()), OpenSim's inverse-dynamics generalized forces, mass matrix, body and
marker kinematics, probe-point kinematics, muscle path lengths and moment arms, plus a small set
with massless tali. Everything is stored with np.savez_compressed; see README.md for the keys.
"""
from __future__ import annotations

import argparse
import datetime as _dt
import hashlib
import json
import sys
import time
from pathlib import Path

import numpy as np
import opensim as osim

REPO_ROOT = Path(__file__).resolve().parents[2]
DEFAULT_MODEL = Path(__file__).resolve().parents[2] / "gaitstudy" / "data" / "models" / "FullBodyModel_Hamner2010_v2_0.osim"
DEFAULT_OUT = REPO_ROOT / "tests" / "model" / "osim" / "fixtures" / "hamner_opensim.npz"

ROTATIONAL, TRANSLATIONAL = 1, 2  # Coordinate::MotionType values
# (qd bound, qdd bound) per motion type: rad/s, rad/s^2 for rotational; m/s, m/s^2 translational
SPEED_BOUND = {ROTATIONAL: 2.0, TRANSLATIONAL: 0.5}
ACCEL_BOUND = {ROTATIONAL: 10.0, TRANSLATIONAL: 2.0}
PROBE_LOCAL = np.array([[0.05, -0.1, 0.02], [-0.03, 0.04, -0.06]])
TALUS_BODIES = ("talus_r", "talus_l")


def log(msg: str) -> None:
    print(msg, flush=True)


def sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def rotation_to_numpy(R) -> np.ndarray:
    return np.array([[R.get(i, j) for j in range(3)] for i in range(3)])


# ---------------------------------------------------------------------------------------------
# model set-up


def build_model(path: Path, talus_mass_zero: bool = False, talus_inertia_zero: bool = False):
    """Load the model, unlock and unclamp every coordinate, disable every force of the ForceSet.

    Returns (model, state, steps) where steps lists what was changed (for the metadata)."""
    model = osim.Model(str(path))
    steps: list[str] = []
    cs = model.getCoordinateSet()
    locked, clamped, prescribed = [], [], []
    for i in range(cs.getSize()):
        c = cs.get(i)
        if c.get_locked():
            locked.append(c.getName())
        if c.get_clamped():
            clamped.append(c.getName())
        if c.get_prescribed():
            prescribed.append(c.getName())
        c.set_locked(False)
        c.set_clamped(False)
        c.set_prescribed(False)
    steps.append(f"Coordinate.set_locked(False) on all {cs.getSize()} coordinates "
                 f"(locked in the file: {', '.join(locked) or 'none'})")
    steps.append(f"Coordinate.set_clamped(False) on all coordinates "
                 f"(clamped in the file: {len(clamped)})")
    steps.append(f"Coordinate.set_prescribed(False) on all coordinates "
                 f"(prescribed in the file: {', '.join(prescribed) or 'none'})")
    fs = model.getForceSet()
    for i in range(fs.getSize()):
        fs.get(i).set_appliesForce(False)
    steps.append(f"Force.set_appliesForce(False) on all {fs.getSize()} forces of the ForceSet "
                 "(muscles); path lengths and moment arms are geometric and unaffected")
    if talus_mass_zero:
        for name in TALUS_BODIES:
            b = model.getBodySet().get(name)
            b.setMass(0.0)
            if talus_inertia_zero:
                b.setInertia(osim.Inertia(0.0, 0.0, 0.0))
        steps.append("Body.setMass(0) on " + ", ".join(TALUS_BODIES)
                     + (" and Body.setInertia(0)" if talus_inertia_zero else
                        " (inertia left as in the file)"))
    steps.append("gravity kept as in the file")
    state = model.initSystem()
    if model.getConstraintSet().getSize() != 0:
        raise RuntimeError("model has constraints; fixture assumes none")
    for i in range(cs.getSize()):
        if cs.get(i).isConstrained(state):
            raise RuntimeError(f"coordinate {cs.get(i).getName()} still constrained")
    return model, state, steps


def coordinate_u_index(model, state) -> tuple[np.ndarray, dict]:
    """Index of each coordinate (CoordinateSet order) in the Simbody Q and U vectors.

    Derived from the mobilized-body index and the coordinate's index within its mobilizer
    (getBodyIndex / getMobilizerQIndex: the U block of a mobilized body follows those of the
    mobilized bodies with lower index), then verified by setting one coordinate at a time and
    locating the single changed entry of the state's Q and U vectors."""
    cs = model.getCoordinateSet()
    n = cs.getSize()
    if state.getNQ() != n or state.getNU() != n:
        raise RuntimeError(f"nq={state.getNQ()} nu={state.getNU()} != {n} coordinates")
    mobod = np.array([cs.get(i).getBodyIndex() for i in range(n)])
    local = np.array([cs.get(i).getMobilizerQIndex() for i in range(n)])
    nu_of = {int(b): int(np.sum(mobod == b)) for b in np.unique(mobod)}
    start, acc = {}, 0
    for b in sorted(nu_of):
        start[b] = acc
        acc += nu_of[b]
    derived = np.array([start[int(mobod[i])] + local[i] for i in range(n)])

    # empirical check on a copy of the state
    s = osim.State(state)
    zeros = osim.Vector(n, 0.0)
    u_found = np.full(n, -1)
    q_found = np.full(n, -1)
    q0 = s.getQ().to_numpy().copy()
    for i in range(n):
        c = cs.get(i)
        s.setU(zeros)
        c.setSpeedValue(s, 1.0)
        u = s.getU().to_numpy()
        nz = np.flatnonzero(u)
        if len(nz) != 1 or u[nz[0]] != 1.0:
            raise RuntimeError(f"setSpeedValue({c.getName()}) changed U entries {nz}")
        u_found[i] = nz[0]
        s.setQ(osim.Vector.createFromMat(q0))
        c.setValue(s, q0[derived[i]] + 0.125, False)
        dq = s.getQ().to_numpy() - q0
        nz = np.flatnonzero(dq)
        if len(nz) != 1:
            raise RuntimeError(f"setValue({c.getName()}) changed Q entries {nz}")
        q_found[i] = nz[0]
        s.setQ(osim.Vector.createFromMat(q0))
    ok_u = bool(np.array_equal(u_found, derived))
    ok_q = bool(np.array_equal(q_found, derived))
    if not (ok_u and ok_q):
        raise RuntimeError(f"mobility mapping mismatch: derived {derived}, U {u_found}, Q {q_found}")
    check = {
        "method": "derived from getBodyIndex()/getMobilizerQIndex(); verified by setSpeedValue and "
                  "setValue one coordinate at a time (exactly one U / Q entry changes, at the "
                  "derived index)",
        "u_matches": ok_u,
        "q_matches": ok_q,
        "identity": bool(np.array_equal(derived, np.arange(n))),
    }
    return derived.astype(np.int64), check


# ---------------------------------------------------------------------------------------------
# sampling and evaluation


def sample_states(model, rng, n_states: int):
    cs = model.getCoordinateSet()
    nc = cs.getSize()
    lo = np.array([cs.get(i).getRangeMin() for i in range(nc)])
    hi = np.array([cs.get(i).getRangeMax() for i in range(nc)])
    mtype = np.array([int(cs.get(i).getMotionType()) for i in range(nc)])
    if not set(mtype) <= {ROTATIONAL, TRANSLATIONAL}:
        raise RuntimeError(f"unexpected motion types {set(mtype)}")
    vb = np.array([SPEED_BOUND[t] for t in mtype])
    ab = np.array([ACCEL_BOUND[t] for t in mtype])
    q = rng.uniform(lo, hi, size=(n_states, nc))
    qd = rng.uniform(-vb, vb, size=(n_states, nc))
    qdd = rng.uniform(-ab, ab, size=(n_states, nc))
    return q, qd, qdd


class Evaluator:
    def __init__(self, model, state, uidx: np.ndarray):
        self.model = model
        self.state = state
        self.uidx = uidx
        self.n = len(uidx)
        self.cs = model.getCoordinateSet()
        self.ids = osim.InverseDynamicsSolver(model)
        self.matter = model.getMatterSubsystem()

    def to_mob(self, x_coord: np.ndarray) -> np.ndarray:
        out = np.empty(self.n)
        out[self.uidx] = x_coord
        return out

    def set_state(self, q: np.ndarray, qd: np.ndarray) -> None:
        s = self.state
        s.setQ(osim.Vector.createFromMat(self.to_mob(q)))
        s.setU(osim.Vector.createFromMat(self.to_mob(qd)))
        self.model.realizeVelocity(s)

    def check_state(self, q: np.ndarray, qd: np.ndarray) -> float:
        """Largest difference between the coordinates' own getValue/getSpeedValue and (q, qd)."""
        s = self.state
        got_q = np.array([self.cs.get(i).getValue(s) for i in range(self.n)])
        got_u = np.array([self.cs.get(i).getSpeedValue(s) for i in range(self.n)])
        return float(max(np.abs(got_q - q).max(), np.abs(got_u - qd).max()))

    def tau(self, qdd: np.ndarray) -> np.ndarray:
        """Inverse-dynamics generalized forces (coordinate order) at the current (q, qd)."""
        res = self.ids.solve(self.state, osim.Vector.createFromMat(self.to_mob(qdd)))
        return res.to_numpy()[self.uidx]

    def mass_matrix(self) -> np.ndarray:
        M = osim.Matrix()
        self.matter.calcM(self.state, M)
        Mm = M.to_numpy()
        return Mm[np.ix_(self.uidx, self.uidx)]


def dynamics_set(ev: Evaluator, q, qd, qdd, label: str):
    """tau_id and M for every state, with the consistency checks; returns (tau, M, checks)."""
    n_states = q.shape[0]
    tau = np.empty_like(q)
    M = np.empty((n_states, ev.n, ev.n))
    err_state = err_mqdd = err_sym = 0.0
    rel_mqdd = 0.0
    for k in range(n_states):
        ev.set_state(q[k], qd[k])
        err_state = max(err_state, ev.check_state(q[k], qd[k]))
        tau[k] = ev.tau(qdd[k])
        tau0 = ev.tau(np.zeros(ev.n))
        M[k] = ev.mass_matrix()
        d = tau[k] - tau0 - M[k] @ qdd[k]
        err_mqdd = max(err_mqdd, float(np.abs(d).max()))
        rel_mqdd = max(rel_mqdd, float(np.abs(d).max() / max(1.0, np.abs(tau[k] - tau0).max())))
        err_sym = max(err_sym, float(np.abs(M[k] - M[k].T).max()))
    # column check of M at the first state: tau(q, 0, e_j) - tau(q, 0, 0) is column j of M
    ev.set_state(q[0], np.zeros(ev.n))
    t00 = ev.tau(np.zeros(ev.n))
    cols = np.column_stack([ev.tau(np.eye(ev.n)[j]) - t00 for j in range(ev.n)])
    err_cols = float(np.abs(cols - M[0]).max())
    checks = {
        "max_abs_state_setting_error": err_state,
        "max_abs_tau_minus_tau0_minus_M_qdd": err_mqdd,
        "max_rel_tau_minus_tau0_minus_M_qdd": rel_mqdd,
        "max_abs_M_asymmetry": err_sym,
        "max_abs_M_vs_id_unit_columns_state0": err_cols,
    }
    log(f"[{label}] state setting max err {err_state:.3e}; "
        f"max |tau(q,qd,qdd) - tau(q,qd,0) - M qdd| = {err_mqdd:.3e} (rel {rel_mqdd:.3e}); "
        f"max |M - M^T| = {err_sym:.3e}; max |ID unit columns - M| (state 0) = {err_cols:.3e}")
    return tau, M, checks


def gravity_check(ev: Evaluator, q0: np.ndarray) -> dict:
    """At rest the pelvis translations carry the whole weight: tau[pelvis_ty] = m g."""
    names = [ev.cs.get(i).getName() for i in range(ev.n)]
    ev.set_state(q0, np.zeros(ev.n))
    t = ev.tau(np.zeros(ev.n))
    bs = ev.model.getBodySet()
    mass = sum(bs.get(i).getMass() for i in range(bs.getSize()))
    g = ev.model.getGravity().to_numpy()
    expect = -mass * g  # ground-fixed pelvis translation axes (x, y, z)
    got = np.array([t[names.index(n)] for n in ("pelvis_tx", "pelvis_ty", "pelvis_tz")])
    err = float(np.abs(got - expect).max())
    log(f"gravity check: total mass {mass:.4f} kg, pelvis (tx, ty, tz) force at rest {got}, "
        f"expected {expect}, max err {err:.3e}")
    return {"total_mass": mass, "pelvis_translation_force_at_rest": got.tolist(),
            "expected": expect.tolist(), "max_abs_error": err}


def kinematics_and_muscles(ev: Evaluator, q, qd):
    model, s = ev.model, ev.state
    bs, ms, mus = model.getBodySet(), model.getMarkerSet(), model.getMuscles()
    nb, nm, nmu = bs.getSize(), ms.getSize(), mus.getSize()
    bodies = [bs.get(i) for i in range(nb)]
    markers = [ms.get(i) for i in range(nm)]
    muscles = [mus.get(i) for i in range(nmu)]
    coords = [ev.cs.get(i) for i in range(ev.n)]
    probe_vec = [osim.Vec3(*p) for p in PROBE_LOCAL]
    n_states = q.shape[0]
    out = {
        "body_rotation": np.empty((n_states, nb, 3, 3)),
        "body_origin_position": np.empty((n_states, nb, 3)),
        "body_origin_velocity": np.empty((n_states, nb, 3)),
        "body_angular_velocity": np.empty((n_states, nb, 3)),
        "marker_position": np.empty((n_states, nm, 3)),
        "probe_position": np.empty((n_states, nb * len(probe_vec), 3)),
        "probe_velocity": np.empty((n_states, nb * len(probe_vec), 3)),
        "muscle_length": np.empty((n_states, nmu)),
        "moment_arm": np.zeros((n_states, nmu, ev.n)),
    }
    t0 = time.time()
    for k in range(n_states):
        ev.set_state(q[k], qd[k])
        for b, body in enumerate(bodies):
            T = body.getTransformInGround(s)
            out["body_rotation"][k, b] = rotation_to_numpy(T.R())
            out["body_origin_position"][k, b] = T.p().to_numpy()
            out["body_origin_velocity"][k, b] = body.getLinearVelocityInGround(s).to_numpy()
            out["body_angular_velocity"][k, b] = body.getAngularVelocityInGround(s).to_numpy()
            for j, pv in enumerate(probe_vec):
                p = b * len(probe_vec) + j
                out["probe_position"][k, p] = body.findStationLocationInGround(s, pv).to_numpy()
                out["probe_velocity"][k, p] = body.findStationVelocityInGround(s, pv).to_numpy()
        for j, mk in enumerate(markers):
            out["marker_position"][k, j] = mk.getLocationInGround(s).to_numpy()
        for j, mu in enumerate(muscles):
            out["muscle_length"][k, j] = mu.getGeometryPath().getLength(s)
            for i, c in enumerate(coords):
                out["moment_arm"][k, j, i] = mu.computeMomentArm(s, c)
        if (k + 1) % 20 == 0:
            log(f"  kinematics/muscles: {k + 1}/{n_states} states, {time.time() - t0:.0f} s")
    return out


def moment_arm_fd_check(ev: Evaluator, q, qd, moment_arm, n_check: int = 3, h: float = 1e-6):
    """Compare computeMomentArm with -dL/dq by central differences of the path lengths."""
    mus = ev.model.getMuscles()
    muscles = [mus.get(i) for i in range(mus.getSize())]

    def lengths(qk):
        ev.set_state(qk, np.zeros(ev.n))
        return np.array([mu.getGeometryPath().getLength(ev.state) for mu in muscles])

    err = 0.0
    for k in range(min(n_check, q.shape[0])):
        fd = np.empty((len(muscles), ev.n))
        for i in range(ev.n):
            dq = np.zeros(ev.n)
            dq[i] = h
            fd[:, i] = -(lengths(q[k] + dq) - lengths(q[k] - dq)) / (2 * h)
        err = max(err, float(np.abs(fd - moment_arm[k]).max()))
    ev.set_state(q[0], qd[0])
    log(f"moment arm vs -dL/dq (central differences, h={h}, {n_check} states): max err {err:.3e} m")
    return {"n_states": n_check, "h": h, "max_abs_error_m": err}


# ---------------------------------------------------------------------------------------------


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("model", nargs="?", type=Path, default=DEFAULT_MODEL)
    ap.add_argument("out", nargs="?", type=Path, default=DEFAULT_OUT,
                    help="output .npz (relative paths are taken from the repository root)")
    ap.add_argument("--n", type=int, default=200, help="number of random states")
    ap.add_argument("--n-talus0", type=int, default=20, help="states of the massless-talus set")
    ap.add_argument("--seed", type=int, default=20100101)
    args = ap.parse_args(argv)
    out = args.out if args.out.is_absolute() else REPO_ROOT / args.out
    t_start = time.time()
    osim.Logger.setLevelString("error")  # the file's mesh files are absent: silence the warnings

    model, state, steps = build_model(args.model)
    cs = model.getCoordinateSet()
    uidx, map_check = coordinate_u_index(model, state)
    log(f"mobility mapping: U index of each coordinate {uidx.tolist()}; "
        f"U check {map_check['u_matches']}, Q check {map_check['q_matches']}, "
        f"identity {map_check['identity']}")
    ev = Evaluator(model, state, uidx)

    rng = np.random.default_rng(args.seed)
    q, qd, qdd = sample_states(model, rng, args.n)
    grav = gravity_check(ev, q[0])
    tau, M, dyn_checks = dynamics_set(ev, q, qd, qdd, "main")
    kin = kinematics_and_muscles(ev, q, qd)
    ma_check = moment_arm_fd_check(ev, q, qd, kin["moment_arm"])

    # massless tali: same rng stream, drawn after the main set
    t_q, t_qd, t_qdd = sample_states(model, rng, args.n_talus0)
    talus = {}
    for inertia_zero in (False, True):
        try:
            m0, s0, steps0 = build_model(args.model, True, inertia_zero)
            u0, chk0 = coordinate_u_index(m0, s0)
            if not np.array_equal(u0, uidx):
                raise RuntimeError("massless-talus model has another mobility order")
            e0 = Evaluator(m0, s0, u0)
            tt, MM, c0 = dynamics_set(e0, t_q, t_qd, t_qdd,
                                      "talus0, inertia " + ("zero" if inertia_zero else "kept"))
            talus[inertia_zero] = {"tau": tt, "M": MM, "checks": c0, "steps": steps0,
                                   "accepted": True}
        except Exception as exc:  # report what OpenSim does with a massless body
            log(f"talus0 (inertia zero={inertia_zero}) failed: {exc}")
            talus[inertia_zero] = {"accepted": False, "error": str(exc)}
    if not talus[True]["accepted"]:
        raise RuntimeError("OpenSim refused the massless talus with zero inertia")
    talus_note = {
        "mass_zero_inertia_zero": "accepted",
        "mass_zero_inertia_kept": "accepted" if talus[False]["accepted"]
        else f"refused: {talus[False]['error']}",
    }
    if talus[False]["accepted"]:
        dM = float(np.abs(talus[False]["M"] - talus[True]["M"]).max())
        dT = float(np.abs(talus[False]["tau"] - talus[True]["tau"]).max())
        talus_note["max_abs_difference_kept_vs_zero_inertia"] = {"M": dM, "tau_id": dT}
        log(f"talus0: mass 0 with the file's inertia vs mass 0 with zero inertia: "
            f"max |dM| {dM:.3e}, max |dtau| {dT:.3e}")
    talus_note["stored"] = "mass 0 and inertia 0 on talus_r and talus_l"

    coordinate_names = np.array([cs.get(i).getName() for i in range(cs.getSize())])
    bs = model.getBodySet()
    body_names = np.array([bs.get(i).getName() for i in range(bs.getSize())])
    marker_names = np.array([model.getMarkerSet().get(i).getName()
                             for i in range(model.getMarkerSet().getSize())])
    muscle_names = np.array([model.getMuscles().get(i).getName()
                             for i in range(model.getMuscles().getSize())])
    probe_body = np.repeat(body_names, len(PROBE_LOCAL))
    probe_local = np.tile(PROBE_LOCAL, (len(body_names), 1))

    metadata = {
        "opensim_version": osim.__version__,
        "opensim_version_and_date": osim.GetVersionAndDate(),
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "model_file": str(args.model),
        "model_sha256": sha256(args.model),
        "seed": args.seed,
        "rng": "numpy.random.default_rng(seed); main set q, qd, qdd drawn in that order "
               "(each an N x 37 uniform draw), then the talus0 set the same way",
        "N": args.n,
        "N_talus0": args.n_talus0,
        "date_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "setup_steps": steps,
        "gravity": model.getGravity().to_numpy().tolist(),
        "sampling": {"q": "uniform in [range_min, range_max] of each coordinate",
                     "qd": "uniform in [-2, 2] rad/s (rotational), [-0.5, 0.5] m/s (translational)",
                     "qdd": "uniform in [-10, 10] rad/s^2 (rotational), [-2, 2] m/s^2 "
                            "(translational)"},
        "order": "all per-coordinate axes in CoordinateSet order (coordinate_names); "
                 "Simbody mobility order mapped by coordinate_u_index",
        "mobility_mapping_check": map_check,
        "gravity_check": grav,
        "dynamics_checks": dyn_checks,
        "moment_arm_fd_check": ma_check,
        "talus0": talus_note,
        "talus0_checks": talus[True]["checks"],
        "talus0_setup_steps": talus[True]["steps"],
        "definitions": {
            "tau_id": "InverseDynamicsSolver.solve(state, qdd): M qdd + C(q, qd) - G(q), muscles "
                      "disabled, gravity included",
            "mass_matrix": "SimbodyMatterSubsystem.calcM",
            "body_rotation": "R_GB (ground-from-body): v_G = R @ v_B",
            "body_origin_velocity": "Body.getLinearVelocityInGround (body origin, ground frame)",
            "body_angular_velocity": "Body.getAngularVelocityInGround (ground frame)",
            "marker_position": "Marker.getLocationInGround",
            "probe_position/velocity": "Body.findStationLocationInGround / "
                                       "findStationVelocityInGround of probe_local on probe_body",
            "muscle_length": "Muscle.getGeometryPath().getLength",
            "moment_arm": "Muscle.computeMomentArm(state, coordinate) for every coordinate",
        },
        "units": "SI: m, rad, kg, s, N, N m",
    }

    out.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(
        out,
        coordinate_names=coordinate_names,
        coordinate_u_index=uidx,
        q=q, qd=qd, qdd=qdd,
        tau_id=tau,
        mass_matrix=M,
        body_names=body_names,
        **{k: kin[k] for k in ("body_rotation", "body_origin_position", "body_origin_velocity",
                               "body_angular_velocity")},
        marker_names=marker_names,
        marker_position=kin["marker_position"],
        probe_body=probe_body,
        probe_local=probe_local,
        probe_position=kin["probe_position"],
        probe_velocity=kin["probe_velocity"],
        muscle_names=muscle_names,
        muscle_length=kin["muscle_length"],
        moment_arm=kin["moment_arm"],
        talus0_q=t_q, talus0_qd=t_qd, talus0_qdd=t_qdd,
        talus0_tau_id=talus[True]["tau"],
        talus0_mass_matrix=talus[True]["M"],
        metadata=np.array(json.dumps(metadata, indent=1)),
    )
    log(f"wrote {out} ({out.stat().st_size / 1e6:.2f} MB) in {time.time() - t_start:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
