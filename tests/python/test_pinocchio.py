"""Cross-check of the Rust `kinematics` crate against Pinocchio.

Runs `cargo run --release -q -p kinematics --example dump_dynamics`, rebuilds both presets
(Table I arm, Panda) in Pinocchio from the dumped modified-DH parameters and inertias, and
compares, for every seeded random state:

* RNEA (link side, armature 0) to 1e-12 relative,
* ABA without rotor inertia (armature 0) and with it (armature = rotor inertia B) to 1e-12,
* CRBA mass matrix to 1e-12,
* each link sensor's specific force a - g in sensor axes: Pinocchio's classical frame
  acceleration (LOCAL) minus gravity rotated into the sensor frame, to 1e-12.

Needs `pinocchio` (PyPI package `pin`, tested with pin==4.1.0) and numpy; skipped otherwise.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

pin = pytest.importorskip("pinocchio", reason="PyPI package `pin` (pin==4.1.0) not installed")
np = pytest.importorskip("numpy")

REPO = Path(__file__).resolve().parents[2]
REL_TOL = 1e-12


def _cargo() -> str:
    cargo = os.environ.get("CARGO") or shutil.which("cargo")
    if cargo is None:
        home_cargo = Path.home() / ".cargo" / "bin" / "cargo"
        if home_cargo.exists():
            cargo = str(home_cargo)
    if cargo is None:
        pytest.fail("cargo not found (set CARGO or put cargo on PATH)")
    return cargo


@pytest.fixture(scope="module")
def dump() -> dict:
    out = subprocess.run(
        [_cargo(), "run", "--release", "-q", "-p", "kinematics", "--example", "dump_dynamics"],
        cwd=REPO,
        check=True,
        capture_output=True,
        text=True,
        timeout=1800,
    )
    return json.loads(out.stdout)


def rx(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rz(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def dh_placement(a: float, alpha: float, d: float, theta_offset: float) -> "pin.SE3":
    """Modified DH Rx(alpha) Tx(a) Rz(theta) Tz(d) as a joint placement followed by an RZ joint.

    Rz(q) and Tz(d) commute, so the fixed part is Rx(alpha) Tx(a) Tz(d) Rz(theta_offset).
    Written out independently of the Rust code from the elementary transforms.
    """
    rot = rx(alpha) @ rz(theta_offset)
    pos = rx(alpha) @ np.array([a, 0.0, d])
    return pin.SE3(rot, pos)


def build_model(preset: dict, with_rotor: bool) -> tuple["pin.Model", list[int]]:
    model = pin.Model()
    model.gravity = pin.Motion(np.array(preset["gravity"]), np.zeros(3))
    parent = 0
    for i, (joint, link) in enumerate(zip(preset["joints"], preset["links"])):
        placement = dh_placement(joint["a"], joint["alpha"], joint["d"], joint["theta_offset"])
        parent = model.addJoint(parent, pin.JointModelRZ(), placement, f"joint{i + 1}")
        inertia = pin.Inertia(link["mass"], np.array(link["com"]), np.array(link["inertia_com"]))
        model.appendBodyToJoint(parent, inertia, pin.SE3.Identity())
    model.armature = np.array(preset["rotor_inertia"]) if with_rotor else np.zeros(model.nv)
    frames = []
    for i, s in enumerate(preset["sensors"]):
        # Eq. 7: X_S = [r, -d sin(alpha), d cos(alpha)], R_S = Rx(alpha) Rz(theta):
        # the DH frame Rx(alpha) Tx(r) Rz(theta) Tz(d) on link i+1.
        placement = dh_placement(s["r"], s["alpha"], s["d"], s["theta"])
        frames.append(model.addFrame(pin.Frame(f"sensor{i + 1}", i + 1, placement, pin.FrameType.OP_FRAME)))
    return model, frames


def rel_err(got, expected) -> float:
    got, expected = np.asarray(got), np.asarray(expected)
    return float(np.linalg.norm(got - expected) / max(1.0, np.linalg.norm(expected)))


@pytest.mark.parametrize("name", ["table_one", "panda"])
def test_dynamics_and_sensor_forces_match_pinocchio(dump: dict, name: str) -> None:
    preset = next(p for p in dump["presets"] if p["name"] == name)
    assert len(preset["states"]) >= 100
    model, frames = build_model(preset, with_rotor=False)
    model_rotor, _ = build_model(preset, with_rotor=True)
    data, data_rotor = model.createData(), model_rotor.createData()
    g = np.array(preset["gravity"])
    worst = {"rnea": 0.0, "aba": 0.0, "aba_rotor": 0.0, "crba": 0.0, "specific_force": 0.0}
    for k, st in enumerate(preset["states"]):
        q, qd, qdd, tau = (np.array(st[key]) for key in ("q", "qd", "qdd", "tau"))
        checks = {
            "rnea": (st["rnea"], pin.rnea(model, data, q, qd, qdd)),
            "aba": (st["aba"], pin.aba(model, data, q, qd, tau)),
            "aba_rotor": (st["aba_rotor"], pin.aba(model_rotor, data_rotor, q, qd, tau)),
        }
        m = pin.crba(model, data, q)
        m = np.triu(m) + np.triu(m, 1).T
        checks["crba"] = (st["crba"], m)
        pin.forwardKinematics(model, data, q, qd, qdd)
        pin.updateFramePlacements(model, data)
        forces = []
        for fid in frames:
            acc = pin.getFrameClassicalAcceleration(model, data, fid, pin.ReferenceFrame.LOCAL).linear
            rot = data.oMf[fid].rotation  # sensor axes in the base frame
            forces.append(acc - rot.T @ g)
        checks["specific_force"] = (st["specific_force"], np.array(forces))
        for key, (ours, theirs) in checks.items():
            err = rel_err(ours, theirs)
            worst[key] = max(worst[key], err)
            assert err < REL_TOL, f"{name} state {k} {key}: ours {ours} vs pinocchio {theirs} (rel {err:.2e})"
    print(f"{name}: worst relative errors {worst}")


def test_pinocchio_rigid_limit_equals_rnea_plus_rotor(dump: dict) -> None:
    """Independent of our ABA: Pinocchio's own RNEA with armature equals rnea + B qdd."""
    preset = next(p for p in dump["presets"] if p["name"] == "panda")
    model_rotor, _ = build_model(preset, with_rotor=True)
    data = model_rotor.createData()
    b = np.array(preset["rotor_inertia"])
    for st in preset["states"][:20]:
        q, qd, qdd = (np.array(st[key]) for key in ("q", "qd", "qdd"))
        tau_pin = pin.rnea(model_rotor, data, q, qd, qdd)
        assert rel_err(np.array(st["rnea"]) + b * qdd, tau_pin) < REL_TOL
