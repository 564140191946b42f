"""Cross-check of the URDF reader (`robot::parse_chain` + `robot::model::chain_of`) and the
`kinematics` algorithms on its chains against Pinocchio's own URDF parser.

For each robot of example-robot-data (Panda to its default tip panda_link7 and cut at
panda_link4, UR5, the double pendulum with revolute and with continuous joints), and for our
fixture `fmu-src/robot/tests/data/table_one.urdf` (the Table I preset as a URDF), this runs
`cargo run --release -q -p robot --example dump_urdf_dynamics -- URDF [TIP]` once (128 seeded
random states, 3 seeded sensor points per link), loads the same URDF with
`pin.buildModelFromUrdf`, locks every movable joint that is not on our chain at its neutral
position (q = 0: the Panda's fingers, and joints 5 to 7 for the cut Panda) with
`pin.buildReducedModel`, which lumps their bodies into the chain link they hang from as our
reader does, and compares for every state:

* RNEA τ (armature 0), ABA q̈ (armature 0, and with the dump's rotor inertias as armature),
  CRBA mass matrix (Pinocchio's upper triangle, symmetrised);
* link kinematics in the base frame: each URDF child link frame's rotation (ours: ^0R_i A_iᵀ,
  Pinocchio: oMi.rotation), its origin, ω, ω̇, the origin's linear velocity and classical
  acceleration (Pinocchio's LOCAL spatial velocity/acceleration rotated to the base);
* the specific force a − g at every sensor point, in the sensor's axes: a Pinocchio frame on
  the URDF link at the placement the dump gives in that link's frame (A_i ^iR_S, A_i ^iX_S),
  its classical LOCAL acceleration minus gravity rotated into the frame.

Error measure: for each quantity of each state (a vector, a matrix, or all links' vectors
stacked), ``norm(ours - pinocchio) / max(1, norm(pinocchio))`` (Frobenius norm); it must stay
below 1e-10. The worst per robot and quantity is printed (`pytest -s`).

Needs `pinocchio` (PyPI `pin`), numpy and the PyPI `example-robot-data` (its URDFs, found
through the installed distribution's files); skipped otherwise.
"""

from __future__ import annotations

import importlib.metadata
import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

pin = pytest.importorskip("pinocchio", reason="PyPI package `pin` not installed")
np = pytest.importorskip("numpy")

REPO = Path(__file__).resolve().parents[2]
REL_TOL = 1e-10
N_STATES = 128

# (id, path under example-robot-data's robots/, tip link or None for the reader's default)
ROBOTS = [
    ("panda", "panda_description/urdf/panda.urdf", None),
    ("panda_to_link4", "panda_description/urdf/panda.urdf", "panda_link4"),
    ("ur5", "ur_description/urdf/ur5_robot.urdf", None),
    ("double_pendulum", "double_pendulum_description/urdf/double_pendulum.urdf", None),
    (
        "double_pendulum_continuous",
        "double_pendulum_description/urdf/double_pendulum_continuous.urdf",
        None,
    ),
    # Our fixture: the Table I preset written as a URDF (fmu-src/robot/tests/table_one_urdf.rs).
    ("table_one_fixture", "repo:fmu-src/robot/tests/data/table_one.urdf", None),
]


def robots_dir() -> Path:
    """example-robot-data's robots/ directory, from the installed distribution's files."""
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        pytest.skip("PyPI package `example-robot-data` not installed")
    for f in dist.files or []:
        parts = Path(str(f)).parts
        if "example-robot-data" in parts and "robots" in parts:
            i = parts.index("robots")
            path = Path(str(dist.locate_file(Path(*parts[: i + 1]))))
            if path.is_dir():
                return path
    pytest.skip("example-robot-data has no robots/ directory")


def _cargo() -> str:
    cargo = os.environ.get("CARGO") or shutil.which("cargo")
    if cargo is None:
        home_cargo = Path.home() / ".cargo" / "bin" / "cargo"
        if home_cargo.exists():
            cargo = str(home_cargo)
    if cargo is None:
        pytest.fail("cargo not found (set CARGO or put cargo on PATH)")
    return cargo


def run_dump(urdf: Path, tip: str | None, extra: list[str], stdin: str | None = None) -> dict:
    args = [str(urdf)] + ([tip] if tip else []) + extra
    out = subprocess.run(
        [_cargo(), "run", "--release", "-q", "-p", "robot", "--example", "dump_urdf_dynamics", "--", *args],
        cwd=REPO,
        check=True,
        capture_output=True,
        text=True,
        input=stdin,
        timeout=1800,
    )
    return json.loads(out.stdout)


class PinChain:
    """The URDF in Pinocchio, reduced to our chain, with the dump's sensors as frames."""

    def __init__(self, urdf: Path, dump: dict, armature: bool = False):
        full = pin.buildModelFromUrdf(str(urdf))
        names = dump["joint_names"]
        lock = [jid for jid in range(1, full.njoints) if full.names[jid] not in names]
        model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
        assert list(model.names)[1:] == names, (list(model.names), names)
        model.gravity = pin.Motion(np.array(dump["gravity"]), np.zeros(3))
        model.armature = np.array(dump["rotor_inertia"]) if armature else np.zeros(model.nv)
        self.joint_ids = [model.getJointId(n) for n in names]
        self.frames = []
        for k, s in enumerate(dump["sensors"]):
            placement = pin.SE3(np.array(s["rotation_urdf"]), np.array(s["position_urdf"]))
            jid = self.joint_ids[s["link"]]
            self.frames.append(model.addFrame(pin.Frame(f"sensor{k}", jid, placement, pin.FrameType.OP_FRAME)))
        self.model = model
        self.data = model.createData()

    def q(self, q: list[float]) -> np.ndarray:
        """Our joint angles as Pinocchio's configuration ((cos, sin) for a continuous joint)."""
        out = np.zeros(self.model.nq)
        for jid, qi in zip(self.joint_ids, q):
            j = self.model.joints[jid]
            if j.nq == 1:
                out[j.idx_q] = qi
            else:
                assert j.nq == 2
                out[j.idx_q : j.idx_q + 2] = (np.cos(qi), np.sin(qi))
        return out

    def v(self, v: list[float]) -> np.ndarray:
        out = np.zeros(self.model.nv)
        for jid, vi in zip(self.joint_ids, v):
            out[self.model.joints[jid].idx_v] = vi
        return out

    def ours_order(self, x: np.ndarray) -> np.ndarray:
        """A Pinocchio joint-space vector in our joint order."""
        return np.array([x[self.model.joints[jid].idx_v] for jid in self.joint_ids])


def rel_err(got, expected) -> float:
    got, expected = np.asarray(got, dtype=float), np.asarray(expected, dtype=float)
    assert got.shape == expected.shape, (got.shape, expected.shape)
    return float(np.linalg.norm(got - expected) / max(1.0, np.linalg.norm(expected)))


def compare(name: str, urdf: Path, dump: dict) -> dict:
    """Compares every state of a dump with Pinocchio; returns the worst errors per quantity."""
    pc, pr = PinChain(urdf, dump), PinChain(urdf, dump, armature=True)
    model, data = pc.model, pc.data
    g = np.array(dump["gravity"])
    idx = [model.joints[j].idx_v for j in pc.joint_ids]
    worst: dict[str, float] = {}
    for k, st in enumerate(dump["states"]):
        q, v, a, tau = pc.q(st["q"]), pc.v(st["qd"]), pc.v(st["qdd"]), pc.v(st["tau"])
        checks = {
            "rnea": (st["rnea"], pc.ours_order(pin.rnea(model, data, q, v, a))),
            "aba": (st["aba"], pc.ours_order(pin.aba(model, data, q, v, tau))),
            "aba_rotor": (st["aba_rotor"], pc.ours_order(pin.aba(pr.model, pr.data, q, v, tau))),
        }
        m = pin.crba(model, data, q)
        m = np.triu(m) + np.triu(m, 1).T
        checks["crba"] = (st["crba"], m[np.ix_(idx, idx)])
        pin.forwardKinematics(model, data, q, v, a)
        pin.updateFramePlacements(model, data)
        theirs: dict[str, list] = {key: [] for key in ("rotation_urdf", "position", "omega", "omega_dot", "velocity", "accel")}
        for jid in pc.joint_ids:
            rot, vel, acc = data.oMi[jid].rotation, data.v[jid], data.a[jid]
            theirs["rotation_urdf"].append(rot)
            theirs["position"].append(data.oMi[jid].translation)
            theirs["omega"].append(rot @ vel.angular)
            theirs["omega_dot"].append(rot @ acc.angular)
            theirs["velocity"].append(rot @ vel.linear)
            theirs["accel"].append(rot @ (acc.linear + np.cross(vel.angular, vel.linear)))
        for key, values in theirs.items():
            checks[key] = ([link[key] for link in st["links"]], np.array(values))
        forces = []
        for fid in pc.frames:
            acc = pin.getFrameClassicalAcceleration(model, data, fid, pin.ReferenceFrame.LOCAL).linear
            forces.append(acc - data.oMf[fid].rotation.T @ g)
        checks["specific_force"] = (st["specific_force"], np.array(forces))
        for key, (ours, pin_value) in checks.items():
            err = rel_err(ours, pin_value)
            worst[key] = max(worst.get(key, 0.0), err)
            assert err < REL_TOL, f"{name} state {k} {key}: ours {ours} vs pinocchio {pin_value} (rel {err:.2e})"
    return worst


@pytest.mark.parametrize("name,path,tip", ROBOTS, ids=[r[0] for r in ROBOTS])
def test_urdf_chain_dynamics_match_pinocchio(name: str, path: str, tip: str | None) -> None:
    urdf = REPO / path.removeprefix("repo:") if path.startswith("repo:") else robots_dir() / path
    if not urdf.exists():
        pytest.skip(f"{urdf} not found")
    dump = run_dump(urdf, tip, ["--seed", str(4000 + len(name)), "--count", str(N_STATES)])
    assert len(dump["states"]) >= 100
    if tip is not None:
        assert dump["tip"] == tip
    worst = compare(name, urdf, dump)
    print(f"\n{name} ({dump['tip']}, joints {dump['joint_names']}): worst relative errors")
    for key, err in worst.items():
        print(f"  {key:15} {err:.2e}")


def test_states_from_stdin_match_pinocchio() -> None:
    """The dump's `--stdin` mode: states drawn here (numpy, seeded) come back unchanged."""
    urdf = robots_dir() / "ur_description/urdf/ur5_robot.urdf"
    if not urdf.exists():
        pytest.skip(f"{urdf} not found")
    rng = np.random.default_rng(77)
    states = [
        {
            "q": rng.uniform(-6.0, 6.0, 6).tolist(),
            "qd": rng.uniform(-3.0, 3.0, 6).tolist(),
            "qdd": rng.uniform(-20.0, 20.0, 6).tolist(),
            "tau": rng.uniform(-50.0, 50.0, 6).tolist(),
        }
        for _ in range(20)
    ]
    dump = run_dump(urdf, None, ["--stdin"], stdin=json.dumps(states))
    assert [{k: s[k] for k in ("q", "qd", "qdd", "tau")} for s in dump["states"]] == states
    compare("ur5 (stdin)", urdf, dump)


def test_reduced_panda_lumps_like_ours() -> None:
    """Independent of our dynamics: Pinocchio's reduced Panda (fingers locked) has the mass of
    the full URDF, and our chain's joint names are Pinocchio's revolute joints in order."""
    urdf = robots_dir() / "panda_description/urdf/panda.urdf"
    if not urdf.exists():
        pytest.skip(f"{urdf} not found")
    dump = run_dump(urdf, None, ["--count", "1"])
    full = pin.buildModelFromUrdf(str(urdf))
    pc = PinChain(urdf, dump)
    mass = lambda m: sum(m.inertias[j].mass for j in range(1, m.njoints))  # noqa: E731
    assert abs(mass(full) - mass(pc.model)) < 1e-12
    assert dump["joint_names"] == [f"panda_joint{i}" for i in range(1, 8)]
