"""target/fmu/calibration.ssp (written by ``harness pack``) under libcosim, compared with the
harness.

The system: JointTrajectory (``mode = "calibration"``) → FlexibleJointArm (25 °C) →
JointStateEstimator (``mode = "calibrate"``), with an Integer connection
(``trajectory.excited_joint → calibrator.calibration_joint``) and String, Integer and Boolean
parameter bindings and no String binding (OMSimulator and Simulink-style masters refuse them):
the calibration is the calibrator's ``cal[i].*`` outputs; a runner that wants the JSON file
sets ``calibration.output_file`` (``harness calibrate`` does, and so does this test).

libcosim runs it in its own working directory for 31.5 s: joint 1's window (31 s) closes, the
calibrator solves sensor 1 and writes the file; libcosim's teardown terminates the FMU, which
re-solves every sensor with the data so far and writes the file again. The harness runs the
same SSP with ``--jacobi`` (libcosim's fixed-step algorithm is Jacobi) to the same time with the
output file redirected by ``--param``. Sensor 1, well determined by its own joint's window, must
agree to 1e-9 (m, rad, m/s²) with the same observability; the other sensors, solved from joint
1's motion only, are ill-conditioned and only present in both files. The full sequence and the
accuracy against the plant's truth are tested by harness/tests/calibrate.rs.
"""

from __future__ import annotations

import json
import subprocess
import sys
import zipfile

import pytest

import qddot_fmpy as q

STOP = 31.5
H = 1e-3


def ssd_text(ssp):
    with zipfile.ZipFile(ssp) as z:
        return z.read("SystemStructure.ssd").decode()


def test_no_packed_system_binds_a_string(packed):
    for name in ("default.ssp", "calibration.ssp"):
        text = ssd_text(packed[name])
        assert "<ssv:Parameter" in text, name
        assert "ssv:String" not in text, name


def test_calibration_ssp_declares_the_calibration_system(packed):
    ssp = packed["calibration.ssp"]
    comps = q.ssd_components(ssp)
    assert {n: m for n, (m, _) in comps.items()} == {
        "trajectory": q.TRAJECTORY, "plant": q.PLANT, "calibrator": q.ESTIMATOR,
    }
    # Enumerations are bound as their items' values (ssv:Integer).
    traj_mode = q.fmu_items(ssp.parent / f"{q.TRAJECTORY}.fmu", "mode")
    est_mode = q.fmu_items(ssp.parent / f"{q.ESTIMATOR}.fmu", "mode")
    assert comps["trajectory"][1]["mode"] == traj_mode["calibration"]
    assert comps["plant"][1]["temperature.varying"] is False
    assert comps["calibrator"][1]["mode"] == est_mode["calibrate"]
    assert "calibration.output_file" not in comps["calibrator"][1]
    conns = q.ssd_connections(ssp)
    assert ("trajectory", "excited_joint", "calibrator", "calibration_joint") in conns
    for i in q.JOINTS:
        assert ("plant", f"qdd[{i}]", "calibrator", f"qdd_ref[{i}]") in conns
    # 7 joints × 31 s + 5 steps.
    assert 'stopTime="217.005"' in ssd_text(ssp)


@pytest.fixture(scope="module")
def libcosim_file(packed, tmp_path_factory):
    pytest.skip(
        "libcosimpy 0.0.6 ignores FMI 2.0 Enumeration variables, so the calibrator's `mode` "
        "cannot be set to `calibrate` (test_ssp.py checks the limitation)"
    )
    folder = tmp_path_factory.mktemp("calibration_ssp")
    with zipfile.ZipFile(packed["calibration.ssp"]) as z:
        z.extractall(folder)
    cwd = tmp_path_factory.mktemp("libcosim_cwd")
    script = q.REPO / "tests" / "python" / "run_libcosim.py"
    p = subprocess.run(
        [sys.executable, str(script), str(folder), str(STOP), str(H), str(cwd / "trace.csv"),
         "plant.q[1]", "calibrator.cal[1].d"],
        capture_output=True, text=True, timeout=600, cwd=cwd,
    )
    assert p.returncode == 0, (
        f"libcosim exited with {p.returncode}\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}"
    )
    path = cwd / "calibration.json"
    assert path.is_file(), "libcosim's calibrator wrote no calibration.json in its working directory"
    return json.loads(path.read_text())


@pytest.fixture(scope="module")
def harness_file(packed, tmp_path_factory):
    out = tmp_path_factory.mktemp("harness_cal")
    path = out / "calibration.json"
    q.run_harness(
        packed["calibration.ssp"], out, "--stop-time", str(STOP), "--jacobi",
        "--param", f"calibrator.calibration.output_file={path}", "--record", "plant.q[1]",
    )
    return json.loads(path.read_text())


def test_libcosim_calibrates_sensor_1_like_the_harness(libcosim_file, harness_file):
    for f in (libcosim_file, harness_file):
        assert f["format"] == "qddot-calibration/1"
    mine = {s["link"]: s for s in libcosim_file["sensors"]}
    theirs = {s["link"]: s for s in harness_file["sensors"]}
    assert set(mine) == set(theirs) and 1 in mine
    a, b = mine[1], theirs[1]
    assert a["observable"] == b["observable"]
    diffs = [abs(a["pose"][k] - b["pose"][k]) for k in ("d", "theta", "r", "alpha")]
    diffs += [abs(x - y) for x, y in zip(a["bias"], b["bias"])]
    print(f"\nsensor 1, libcosim vs harness --jacobi: max difference {max(diffs):.2e}")
    assert max(diffs) < 1e-9, diffs
    # sensor 1 really was solved (not left at the nominal d = 60 mm, r = 80 mm)
    assert abs(a["pose"]["d"] - 0.060) > 1e-3 and abs(a["pose"]["r"] - 0.080) > 1e-3
