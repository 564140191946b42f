"""Each packed FMU on its own: validators (fmpy, fmutool) and fmpy.simulate_fmu in
Co-Simulation, with default and non-default parameters and with CSV inputs: tests/reference's
(see tests/reference/README.md) and, for the estimator, a fresh recording of the packed plant
in the same format (make_reference.py's, into a temporary folder).

Expectations come from physics and closed forms, never from earlier runs of the FMUs:
finite differences of the trajectory, Hooke's law for the joint spring, the Coulomb-friction
dead-band of the motor PD controller, backward differences for the `fd` estimator.
"""

from __future__ import annotations

import subprocess

import fmpy
import numpy as np
import pytest
from fmpy.util import read_csv as fmpy_read_csv
from fmpy.validation import validate_fmu

import qddot_fmpy as q

REFERENCE = q.REPO / "tests" / "reference"
H = 1e-3


def simulate(path, **kw):
    kw.setdefault("fmi_type", "CoSimulation")
    return fmpy.simulate_fmu(str(path), **kw)


# --------------------------------------------------------------------------------------------
# validators


@pytest.mark.parametrize("model", q.MODELS)
def test_fmpy_validate_finds_no_problem(packed, model):
    problems = validate_fmu(str(packed[model]))
    assert problems == [], f"fmpy.validation.validate_fmu({model}.fmu): {problems}"


@pytest.mark.parametrize("model", q.MODELS)
def test_fmutool_check_reports_no_semantic_error(packed, model):
    fmutool = q.VENV_BIN / "fmutool"
    p = subprocess.run(
        [str(fmutool), "-input", str(packed[model]), "-check"],
        capture_output=True, text=True, timeout=120,
    )
    out = p.stdout + p.stderr
    assert p.returncode == 0, out
    assert "No semantic error" in out, out
    assert "ERROR" not in out, out


# --------------------------------------------------------------------------------------------
# JointTrajectory


def trajectory_columns(result):
    qd = np.column_stack([result[f"q_d[{i}]"] for i in q.JOINTS])
    v = np.column_stack([result[f"qd_d[{i}]"] for i in q.JOINTS])
    a = np.column_stack([result[f"qdd_d[{i}]"] for i in q.JOINTS])
    return qd, v, a


def assert_derivatives_consistent(t, x, dx, what):
    """Central differences of x match dx (error O(h²·x''') ≪ the tolerance)."""
    fd = (x[2:] - x[:-2]) / (t[2:] - t[:-2])[:, None]
    scale = np.max(np.abs(dx)) + 1e-12
    err = np.max(np.abs(fd - dx[1:-1]))
    assert err < 1e-3 * scale, f"{what}: central difference differs by {err:.3e} (scale {scale:.3e})"


def test_trajectory_default_derivatives_are_consistent(packed):
    r = simulate(packed[q.TRAJECTORY], stop_time=3.0, output_interval=H)
    qd, v, a = trajectory_columns(r)
    t = r["time"]
    assert np.max(np.abs(v)) > 1e-2, "the default multi-sine should move"
    assert_derivatives_consistent(t, qd, v, "q_d → qd_d")
    assert_derivatives_consistent(t, v, a, "qd_d → qdd_d")


def test_trajectory_seed_changes_the_motion_reproducibly(packed):
    kw = dict(stop_time=3.0, output_interval=H)
    r1 = simulate(packed[q.TRAJECTORY], **kw)
    r1b = simulate(packed[q.TRAJECTORY], **kw)
    r2 = simulate(packed[q.TRAJECTORY], start_values={"seed": 2}, **kw)
    q1, _, _ = trajectory_columns(r1)
    q1b, _, _ = trajectory_columns(r1b)
    q2, v2, a2 = trajectory_columns(r2)
    assert np.array_equal(q1, q1b), "same seed, different motion"
    assert np.max(np.abs(q1 - q2)) > 1e-2, "seed 2 gives the same motion as seed 1"
    assert_derivatives_consistent(r2["time"], q2, v2, "seed 2: q_d → qd_d")
    assert_derivatives_consistent(r2["time"], v2, a2, "seed 2: qd_d → qdd_d")


def test_trajectory_hold_stays_at_home(packed):
    home = [0.1, 0.5, -0.2, -1.0, 0.3, 0.8, -0.4]
    hold = q.fmu_items(packed[q.TRAJECTORY], "mode")["hold"]  # an Enumeration: its value
    sv = {"mode": hold, **{f"home[{i}]": home[i - 1] for i in q.JOINTS}}
    r = simulate(packed[q.TRAJECTORY], stop_time=1.0, output_interval=0.01, start_values=sv)
    qd, v, a = trajectory_columns(r)
    assert np.allclose(qd, np.array(home)[None, :], rtol=0, atol=1e-12)
    assert np.all(v == 0) and np.all(a == 0)


# --------------------------------------------------------------------------------------------
# FlexibleJointArm with FlexibleJointArm_in.csv (ramp to a target posture, then hold)


def plant_input():
    return fmpy_read_csv(str(REFERENCE / "FlexibleJointArm_in.csv"))


def test_plant_input_csv_names_the_inputs(models):
    header = open(REFERENCE / "FlexibleJointArm_in.csv").readline().strip().split(",")
    names = [h.strip('"') for h in header]
    assert names[0] == "time"
    assert names[1:] == models[q.PLANT].names("input")


PLANT_OUT = [f"{b}[{i}]" for b in ("q", "qd", "theta_meas", "tau_J_meas") for i in q.JOINTS]


@pytest.fixture(scope="module")
def plant_default(packed):
    return simulate(packed[q.PLANT], stop_time=3.0, output_interval=H, input=plant_input(), output=PLANT_OUT)


def md_start(models, model, name):
    return float(models[model].variables[name].start)


def test_plant_tracks_the_held_posture(models, plant_default):
    r = plant_default
    inp = plant_input()
    target = np.array([inp[f"q_d[{i}]"][-1] for i in q.JOINTS])
    hold = r["time"] >= 2.5
    for i in q.JOINTS:
        err = np.max(np.abs(r[f"q[{i}]"][hold] - target[i - 1]))
        # Static error bound of a motor-side PD against Coulomb friction c: |Δθ| ≤ c / kp (the
        # inverse-dynamics feed-forward cancels gravity, so the link sits where the motor does).
        c = md_start(models, q.PLANT, f"friction.coulomb[{i}]")
        kp = md_start(models, q.PLANT, f"controller.kp[{i}]")
        assert err < c / kp, f"joint {i}: |q − q_d| = {err:.3e} rad over the hold, bound c/kp = {c / kp:.3e}"
        assert np.max(np.abs(r[f"qd[{i}]"][hold])) < 1e-2, f"joint {i} not at rest"
    # During the ramp the link follows the moving reference closely.
    q0 = np.array([inp[f"q_d[{i}]"][0] for i in q.JOINTS])
    ramp = (r["time"] > 0.1) & (r["time"] < 0.5)
    for i in q.JOINTS:
        ref = q0[i - 1] + (target[i - 1] - q0[i - 1]) * r["time"][ramp] / 0.5
        assert np.max(np.abs(r[f"q[{i}]"][ramp] - ref)) < 1e-2, f"joint {i} does not follow the ramp"


def test_plant_joint_stiffness_obeys_hookes_law(packed, models, plant_default):
    """Joint 2 carries the arm's weight: the spring deflection θ − q = τ_J / K (Spong's model),
    so dividing K[2] by 10 multiplies the deflection by 10 at the same held posture."""
    K = md_start(models, q.PLANT, "K[2]")
    soft = simulate(
        packed[q.PLANT], stop_time=3.0, output_interval=H, input=plant_input(), output=PLANT_OUT,
        start_values={"K[2]": K / 10},
    )
    hold = plant_default["time"] >= 2.5
    res = {}
    for label, r, k in (("default", plant_default, K), ("K/10", soft, K / 10)):
        deflection = np.mean(r["theta_meas[2]"][hold] - r["q[2]"][hold])
        tau = np.mean(r["tau_J_meas[2]"][hold])
        assert abs(tau) > 5.0, f"{label}: joint 2 should carry gravity load, τ_J = {tau}"
        assert deflection * k == pytest.approx(tau, rel=0.03), f"{label}: (θ − q)·K vs τ_J"
        res[label] = deflection
    assert res["K/10"] / res["default"] == pytest.approx(10.0, rel=0.05)
    # the other joints keep their stiffness: same deflection
    for i in (4,):
        d0 = np.mean(plant_default[f"theta_meas[{i}]"][hold] - plant_default[f"q[{i}]"][hold])
        d1 = np.mean(soft[f"theta_meas[{i}]"][hold] - soft[f"q[{i}]"][hold])
        assert d1 == pytest.approx(d0, rel=0.05)


def test_plant_runs_with_default_inputs_at_rest(packed):
    """No input file: the start values hold the initial posture; the arm stays there."""
    r = simulate(packed[q.PLANT], stop_time=0.5, output_interval=0.01, output=PLANT_OUT)
    q0 = [0.0, 0.6, 0.0, -1.3, 0.0, 0.9, 0.0]
    for i in q.JOINTS:
        assert np.max(np.abs(r[f"q[{i}]"] - q0[i - 1])) < 1e-3


# --------------------------------------------------------------------------------------------
# JointStateEstimator with JointStateEstimator_in.csv (recorded plant measurements)

EST_OUT = [f"{b}[{i}]" for b in ("q_hat", "qd_hat", "qdd_hat") for i in q.JOINTS]


@pytest.fixture(scope="module")
def recording(packed, tmp_path_factory):
    """JointStateEstimator_in.csv and _truth.csv recorded afresh from the packed FMUs (the
    recording of make_reference.py, same format, into a temporary folder): the estimator is
    scored on the plant as it is now, whose sensor mounting may have changed since
    tests/reference was recorded (its files only need to be realistic input)."""
    import make_reference

    folder = tmp_path_factory.mktemp("estimator_recording")
    make_reference.write_estimator_files(folder, {m: packed[m] for m in (q.TRAJECTORY, q.PLANT)})
    return folder


def estimator_input(folder):
    return fmpy_read_csv(str(folder / "JointStateEstimator_in.csv"))


def truth(folder):
    return q.read_csv(folder / "JointStateEstimator_truth.csv")


@pytest.mark.parametrize("where", ["reference", "recording"])
def test_estimator_input_csv_names_the_inputs(models, recording, where):
    """The CSV holds every input the estimate mode reads by default (q_meas, acc); the
    estimator's other inputs are those of its calibrate mode (described "Calibrate mode: ..."):
    the references q_ref, qd_ref, qdd_ref and calibration_joint, unused when estimating, and
    the gyroscopes gyro[i].x/y/z, read only with use_gyro = true (described "(use_gyro; ...")."""
    folder = REFERENCE if where == "reference" else recording
    header = open(folder / "JointStateEstimator_in.csv").readline().strip().split(",")
    names = [h.strip('"') for h in header]
    assert names[0] == "time"
    model = models[q.ESTIMATOR]
    inputs = model.names("input")
    calibrate_only = [n for n in inputs if (model.variables[n].description or "").startswith("Calibrate mode:")]
    assert sorted(calibrate_only) == sorted(
        [f"{b}[{i}]" for b in ("q_ref", "qd_ref", "qdd_ref") for i in q.JOINTS] + ["calibration_joint"]
    )
    gyro_only = [n for n in inputs if "(use_gyro;" in (model.variables[n].description or "")]
    assert sorted(gyro_only) == sorted(f"gyro[{i}].{a}" for i in q.JOINTS for a in "xyz")
    assert sorted(names[1:]) == sorted(n for n in inputs if n not in calibrate_only + gyro_only)


def make_reference_plant_parameters() -> dict:
    import make_reference

    return make_reference.PLANT_PARAMETERS


def run_estimator(packed, folder, start_values, stop=1.5):
    return simulate(
        packed[q.ESTIMATOR], stop_time=stop, output_interval=H, input=estimator_input(folder),
        output=EST_OUT, start_values=start_values,
    )


def test_estimator_default_ekf_follows_the_measurements(packed, models, recording):
    """The default estimator (ekf) given the recorded plant's TRUE sensors (the study's
    condition, as default.ssp binds them; with the nominal mounting on 0.2 m brackets the EKF's
    accelerometer model is wrong by millimetres and degrees). The estimate at t_{k+1} is the
    filtered value of the sample taken at t_k (fmpy sets the inputs at t_k before
    doStep(t_k, h)). It follows q_meas within the encoder noise, is closer to the truth than
    q_meas itself, and its velocity beats a backward difference of q_meas."""
    sensors = q.plant_true_sensors(models[q.PLANT], make_reference_plant_parameters())
    r = run_estimator(packed, recording, sensors)
    inp, tr = estimator_input(recording), truth(recording)
    n = len(r) - 1
    settled = slice(300, n)  # after 0.3 s
    sigma_q = md_start(models, q.ESTIMATOR, "sigma_q")
    for i in q.JOINTS:
        q_hat = r[f"q_hat[{i}]"][1:]  # row k+1 ↔ sample k
        meas = inp[f"q_meas[{i}]"][:n]
        q_true = tr[f"q[{i}]"][:n]
        assert q.rmse(q_hat[settled], meas[settled]) < 2 * sigma_q, f"joint {i}: q_hat does not follow q_meas"
        assert q.rmse(q_hat[settled], q_true[settled]) < q.rmse(meas[settled], q_true[settled]), f"joint {i}"
        qd_hat = r[f"qd_hat[{i}]"][1:]
        backward = np.diff(meas) / H
        e_filter = q.rmse(qd_hat[settled], tr[f"qd[{i}]"][:n][settled])
        e_fd = q.rmse(backward[299 : n - 1], tr[f"qd[{i}]"][1:n][299:])
        assert e_filter < 0.5 * e_fd, f"joint {i}: EKF q̇ RMSE {e_filter:.3e} vs backward difference {e_fd:.3e}"


def test_estimator_fd_is_the_backward_difference(packed, recording):
    """estimator = "fd": q̂ = y_k, q̂̇ = (y_k − y_{k−1})/h, q̂̈ = (y_k − 2y_{k−1} + y_{k−2})/h²."""
    fd = q.fmu_items(packed[q.ESTIMATOR], "estimator")["fd"]  # an Enumeration: its value
    r = run_estimator(packed, recording, {"estimator": fd}, stop=0.5)
    inp = estimator_input(recording)
    n = len(r) - 1
    for i in q.JOINTS:
        y = inp[f"q_meas[{i}]"][:n]
        out_q = r[f"q_hat[{i}]"][1:]
        out_v = r[f"qd_hat[{i}]"][1:]
        out_a = r[f"qdd_hat[{i}]"][1:]
        # fmpy interpolates the CSV linearly at t_k: exact up to rounding of the weights
        np.testing.assert_allclose(out_q, y, rtol=0, atol=1e-15)
        v = (y[1:] - y[:-1]) / H
        a = (y[2:] - 2 * y[1:-1] + y[:-2]) / H**2
        np.testing.assert_allclose(out_v[1:], v, rtol=1e-9, atol=1e-9 * np.max(np.abs(v)))
        np.testing.assert_allclose(out_a[2:], a, rtol=1e-6, atol=1e-6 * np.max(np.abs(a)))
