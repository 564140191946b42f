"""The default system coupled by a Python Gauss–Seidel master over fmpy's low-level
``FMU2Slave`` (``qddot_fmpy.Master``): JointTrajectory → FlexibleJointArm → four
JointStateEstimator instances (ekf, kf, fd_butterworth, fd), 1 ms steps for 2 s.

Its results must equal the Rust harness's run of target/fmu/default.ssp with the same seeds
(``cargo run --release -q -p harness -- run target/fmu/default.ssp --stop-time 2 --out <tmp>
--quiet``) to 1e-9 relative: two independent masters with the same documented step order.
"""

from __future__ import annotations

import numpy as np
import pytest

import qddot_fmpy as q

STOP = 2.0
H = 1e-3

RECORD = {
    "trajectory": [f"{b}[{i}]" for b in ("q_d", "qd_d", "qdd_d") for i in q.JOINTS],
    "plant": [f"{b}[{i}]" for b in ("q", "qd", "qdd", "q_meas") for i in q.JOINTS]
    + [f"acc[{i}].{a}" for i in q.JOINTS for a in "xyz"],
    **{
        e: [f"{b}[{i}]" for b in ("q_hat", "qd_hat", "qdd_hat") for i in q.JOINTS]
        for e in q.ESTIMATORS
    },
}


@pytest.fixture(scope="module")
def python_gs(models, packed):
    components = q.default_components(packed["default.ssp"])
    master = q.Master(models, components, q.default_connections(), RECORD)
    try:
        return master.run(STOP, H)
    finally:
        master.free()


def test_python_system_is_the_default_ssp(packed, models):
    """Same components and connections as the harness's default.ssp; its bindings are the
    design parameters (modes, seeds, robot, estimator names) plus, for every estimator, the 49
    true-sensor Reals, whose values equal the plant's truth read here through fmpy."""
    ssp = packed["default.ssp"]
    comps = q.default_components(ssp)
    assert {n: m for n, (m, _) in comps.items()} == {n: m for n, (m, _) in q.DEFAULT_DESIGN.items()}
    truth = q.plant_true_sensors(models[q.PLANT], comps["plant"][1])
    assert len(truth) == 49
    for name, (model, design) in q.DEFAULT_DESIGN.items():
        bound = comps[name][1]
        for k, v in design.items():
            # An Enumeration's item is bound as its value (ssv:Integer).
            if models[model].variables[k].type == "Enumeration":
                v = models[model].item_value(k, v)
            assert k in bound and bound[k] == v and type(bound[k]) is type(v), (name, k, bound.get(k))
        extra = {k: v for k, v in bound.items() if k not in design}
        if name in q.ESTIMATORS:
            assert list(extra) == q.TRUE_SENSOR_PARAMETERS, name
            for k, v in extra.items():
                assert isinstance(v, float), (name, k)
                assert v == truth[k], f"{name}.{k} = {v!r}, the plant's truth is {truth[k]!r}"
        else:
            assert extra == {}, (name, extra)
    # the biases are the seeded ones: not zero, within the plant's bound (3 mg)
    biases = [v for k, v in truth.items() if k.startswith("acc_bias")]
    assert 0 < max(abs(b) for b in biases) <= 3e-3 * 9.81 * 1.01
    assert q.ssd_connections(ssp) == set(q.default_connections())


def test_python_gauss_seidel_equals_the_harness(python_gs, harness_default_gs):
    t, cols = python_gs
    h = harness_default_gs
    assert len(h["time"]) == len(t) == round(STOP / H) + 1
    np.testing.assert_array_equal(h["time"], t)
    worst = (0.0, None)
    for name, mine in cols.items():
        assert name in h, f"the harness did not record {name}"
        theirs = h[name]
        # relative to each value, floored at 1e-3 of the column's largest value (zero crossings)
        scale = np.maximum(np.abs(theirs), np.max(np.abs(theirs)) * 1e-3 + 1e-300)
        rel = np.max(np.abs(mine - theirs) / scale)
        if rel > worst[0]:
            worst = (rel, name)
        assert rel <= 1e-9, f"{name}: relative difference {rel:.3e} from the harness"
    print(f"\nPython Gauss–Seidel vs harness: worst relative difference {worst[0]:.3e} ({worst[1]})")


def qdd_rmse(cols, estimator, settle=0.5):
    n0 = int(round(settle / H))
    return float(np.sqrt(np.mean([
        np.mean((cols[f"{estimator}.qdd_hat[{i}]"][n0:] - cols[f"plant.qdd[{i}]"][n0:]) ** 2)
        for i in q.JOINTS
    ])))


def test_ekf_beats_kf_on_acceleration(python_gs):
    """The paper's claim: fusing the accelerometers (EKF) beats the encoder-only constant-jerk
    KF on q̈ (and fd_butterworth); every filter beats plain backward differences by far (RMSE over the joints, after
    0.5 s of settling)."""
    _, cols = python_gs
    e = {k: qdd_rmse(cols, k) for k in q.ESTIMATORS}
    print("\nq̈ RMSE [rad/s²] after 0.5 s: " + ", ".join(f"{k} {v:.4g}" for k, v in e.items()))
    assert e["ekf"] < e["kf"], e
    assert e["ekf"] < e["fd_butterworth"], e
    for k in ("ekf", "kf", "fd_butterworth"):
        assert e[k] < 0.1 * e["fd"], e
