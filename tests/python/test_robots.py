"""FMUs packed for robots other than the default: `harness pack --robot URDF --out DIR` on URDFs
shipped by the `example-robot-data` pip package (UR5: 6 joints, Panda: 7 joints, the double
pendulum: 2 joints) and a one-joint URDF written here; each packed FMU must pass fmpy's
validation and fmutool's check, and a co-simulated study (`harness score`, 15 s multi-sine, the
plant's true sensor poses given to the estimators) must run, with the EKF beating the KF on q̈
on every joint of the UR5 and the Panda. A refused URDF writes nothing.

Needs the pip package `example-robot-data`, fmpy and fmutool; the FMU libraries
built (`.ci/test-all` packs the default robot first, which builds them).
"""

from __future__ import annotations

import importlib.metadata
import json
import subprocess
from pathlib import Path

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

import qddot_fmpy as q

MODELS = q.MODELS
STOP_TIME = "15"


def urdf(rel: str) -> Path:
    """A URDF of the pip package example-robot-data (`robots/<rel>`); skips without it."""
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        pytest.skip("pip package example-robot-data not installed")
    for f in dist.files or []:
        if str(f).endswith(f"example-robot-data/robots/{rel}"):
            return Path(dist.locate_file(f))
    pytest.fail(f"example-robot-data {dist.version} has no robots/{rel}")


ONE_JOINT = """<?xml version="1.0"?>
<robot name="pendulum">
  <link name="base"/>
  <link name="arm">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <joint name="hinge" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <origin xyz="0 0 0.1" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" velocity="3.0" effort="40"/>
  </joint>
</robot>
"""

# The pendulum with a prismatic slide between its hinge and a second, revolute joint: on the
# chain, so refused.
PRISMATIC = ONE_JOINT.replace(
    "</robot>",
    """  <link name="slider">
    <inertial><mass value="0.5"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
  </link>
  <link name="forearm">
    <inertial><mass value="0.5"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="arm"/>
    <child link="slider"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.1" velocity="1" effort="10"/>
  </joint>
  <joint name="wrist" type="revolute">
    <parent link="slider"/>
    <child link="forearm"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="3" effort="10"/>
  </joint>
</robot>""",
)


def pack(robot: Path, out: Path, *extra: str) -> subprocess.CompletedProcess:
    cmd = [*q.harness_command(), "pack", "--no-build", "--quiet", "--robot", str(robot), "--out", str(out), *extra]
    return subprocess.run(cmd, cwd=q.REPO, capture_output=True, text=True, timeout=600)


@pytest.fixture(scope="module")
def packed_robots(tmp_path_factory):
    """name → (directory with the packed FMUs and SSPs, n)."""
    root = tmp_path_factory.mktemp("robots")
    one = root / "pendulum.urdf"
    one.write_text(ONE_JOINT)
    robots = {
        "ur5": (urdf("ur_description/urdf/ur5_robot.urdf"), 6),
        "panda": (urdf("panda_description/urdf/panda.urdf"), 7),
        "double_pendulum": (urdf("double_pendulum_description/urdf/double_pendulum.urdf"), 2),
        "pendulum": (one, 1),
    }
    out = {}
    for name, (path, n) in robots.items():
        d = root / name
        p = pack(path, d)
        assert p.returncode == 0, f"pack --robot {path}:\n{p.stdout}\n{p.stderr}"
        out[name] = (d, n)
    return out


def model_n(fmu: Path) -> int:
    m = q.Model.load(fmu)
    try:
        return sum(1 for v in m.description.modelVariables if v.name.startswith("q_d[") or v.name.startswith("q_meas["))
    finally:
        m.cleanup()


@pytest.mark.parametrize("robot", ["ur5", "panda", "double_pendulum", "pendulum"])
def test_packed_fmus_are_valid_and_sized_for_the_robot(packed_robots, robot):
    d, n = packed_robots[robot]
    guids = set()
    for model in MODELS:
        fmu = d / f"{model}.fmu"
        problems = validate_fmu(str(fmu))
        assert problems == [], f"{robot} {model}: {problems}"
        p = subprocess.run(
            [str(q.VENV_BIN / "fmutool"), "-input", str(fmu), "-check"],
            capture_output=True, text=True, timeout=120,
        )
        assert p.returncode == 0 and "No semantic error" in p.stdout + p.stderr, p.stdout + p.stderr
        md = q.Model.load(fmu)
        try:
            names = {v.name for v in md.description.modelVariables}
            guids.add(md.description.guid)
        finally:
            md.cleanup()
        key = {"JointTrajectory": "q_d", "FlexibleJointArm": "q_meas", "JointStateEstimator": "q_hat"}[model]
        assert f"{key}[{n}]" in names and f"{key}[{n + 1}]" not in names, f"{robot} {model}: not {n} joints"
    assert len(guids) == 3
    # Each robot's FMUs have their own GUIDs, unlike the default robot's.
    for model in MODELS:
        default = q.Model.load(q.fmu_path(model))
        try:
            robot_md = q.Model.load(d / f"{model}.fmu")
            try:
                assert robot_md.description.guid != default.description.guid
            finally:
                robot_md.cleanup()
        finally:
            default.cleanup()


def score(ssp: Path, *extra: str) -> dict:
    cmd = [
        *q.harness_command(), "score", str(ssp), "--no-pack", "--quiet", "--stop-time", STOP_TIME,
        "--estimators", "ekf,kf", "--json", "-", *extra,
    ]
    p = subprocess.run(cmd, cwd=q.REPO, capture_output=True, text=True, timeout=900)
    assert p.returncode == 0, f"{' '.join(cmd)}:\n{p.stdout}\n{p.stderr}"
    return json.loads(p.stdout)


@pytest.mark.parametrize("robot", ["ur5", "panda"])
def test_the_ekf_beats_the_kf_on_every_joint(packed_robots, robot):
    d, n = packed_robots[robot]
    report = score(d / "default.ssp")
    ekf = [j["rmse"] for j in report["estimators"]["ekf"]["qdd"]]
    kf = [j["rmse"] for j in report["estimators"]["kf"]["qdd"]]
    assert len(ekf) == len(kf) == n
    ratios = [e / k for e, k in zip(ekf, kf)]
    assert all(r < 1.0 for r in ratios), f"{robot}: EKF/KF q̈ RMSE per joint {ratios}"


@pytest.mark.parametrize("robot", ["double_pendulum", "pendulum"])
def test_one_and_two_joint_chains_run_end_to_end(packed_robots, robot):
    d, n = packed_robots[robot]
    report = score(d / "default.ssp")
    for name in ("ekf", "kf"):
        qdd = report["estimators"][name]["qdd"]
        assert len(qdd) == n
        for j in qdd:
            assert 0.0 < j["rmse"] < 50.0, f"{robot} {name}: {qdd}"


def test_a_refused_urdf_writes_nothing(tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text(PRISMATIC)
    out = tmp_path / "out"
    p = pack(bad, out)
    assert p.returncode != 0
    message = p.stderr
    assert "prismatic" in message and "slide" in message and "line 24" in message, message
    assert str(bad) in message, message
    assert not out.exists()


def test_a_preset_with_its_own_layout_packs_with_its_own_calibration_sequence(tmp_path):
    """`pack --robot table_one --sensors FILE` carries robot.json: its trajectory centres on
    the preset's home, so calibration.ssp takes the packed trajectory's own amplitudes (the
    default robot's would leave joint 4's limits)."""
    layout = tmp_path / "layout.json"
    layout.write_text(json.dumps({
        "format": "qddot-layout/1",
        "sensors": {"link4": {"position": [0.05, 0.2, 0.03], "theta": 0.0}},
    }))
    out = tmp_path / "out"
    p = pack(Path("table_one"), out, "--sensors", str(layout))
    assert p.returncode == 0, p.stderr
    traj = q.ssd_components(out / "calibration.ssp")["trajectory"][1]
    amplitudes = [traj[f"calibration.amplitude[{i}]"] for i in range(1, 8)]
    md = read_model_description(str(out / f"{q.TRAJECTORY}.fmu"))
    start = {v.name: float(v.start) for v in md.modelVariables if v.name.startswith("calibration.amplitude[")}
    assert amplitudes == [start[f"calibration.amplitude[{i}]"] for i in range(1, 8)]
