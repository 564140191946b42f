"""Changing the communication step mid-run gives correct estimates: F and Q follow h.

The estimator FMU (constant-jerk KF and EKF share the same discretisation) is fed the exact
positions of a cubic q(t) — a motion its constant-jerk model represents exactly — through
fmpy's low-level API, with the step switching 1 ms → 2.5 ms → 0.4 ms → 1 ms. After each switch
the estimates must stay on the cubic's analytic derivatives: a transition matrix F left at the
old h would predict the wrong position every step and the velocity and acceleration estimates
would leave the curve by orders of magnitude more than the tolerance.
"""

import numpy as np

import qddot_fmpy as q


def cubic(t):
    c = np.array([0.1, 0.2, 0.3, 0.4])  # q = c0 + c1 t + c2 t² + c3 t³
    return (
        c[0] + c[1] * t + c[2] * t**2 + c[3] * t**3,
        c[1] + 2 * c[2] * t + 3 * c[3] * t**2,
        2 * c[2] + 6 * c[3] * t,
    )


def run(models, estimator, schedule):
    inst = models[q.ESTIMATOR].instantiate(f"step-change-{estimator}")
    fmu = inst.fmu
    inst.set("estimator", estimator)
    # The positions fed here are exact, not an encoder's low-passed reading: no lag model.
    inst.set("encoder_lag", 0.0)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    qs = q.JOINTS
    fmu.setReal(inst.vrs([f"q_meas[{i}]" for i in qs]), [cubic(0.0)[0]] * 7)
    fmu.exitInitializationMode()
    t, rows = 0.0, []
    for h, duration in schedule:
        n = int(round(duration / h))
        for _ in range(n):
            pos, vel, acc = cubic(t + h)
            fmu.setReal(inst.vrs([f"q_meas[{i}]" for i in qs]), [pos] * 7)
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            t += h
            qd, qdd = inst.get_real(["qd_hat[1]", "qdd_hat[1]"])
            rows.append((t, h, qd, qdd, vel, acc))
    fmu.terminate()
    fmu.freeInstance()
    return np.array(rows)


SCHEDULE = [(1e-3, 2.0), (2.5e-3, 1.0), (4e-4, 1.0), (1e-3, 1.0)]


def test_kf_estimates_follow_the_step_size(models):
    r = run(models, "kf", SCHEDULE)
    t, h, qd, qdd, vel, acc = r.T
    settled = t > 1.0  # the filter's start-up transient
    err_qd = np.abs(qd - vel)[settled]
    err_qdd = np.abs(qdd - acc)[settled]
    print(f"kf after the switches: max |q̇ error| {err_qd.max():.2e} rad/s, max |q̈ error| {err_qdd.max():.2e} rad/s²")
    # The constant-jerk model holds a cubic exactly, so the estimates sit on the analytic
    # derivatives to rounding (measured ~1e-11 rad/s, ~5e-10 rad/s²). A stale F (computed for
    # 1 ms, used at 2.5 ms) mispredicts q by ~(h² − h₀²)/2·q̈ ≈ 2e-5 rad per step, which the
    # filter turns into q̇, q̈ errors many orders of magnitude above these bounds.
    assert err_qd.max() < 1e-6
    assert err_qdd.max() < 1e-5
    # every segment was actually run with its own step
    assert set(np.round(h * 1e4).astype(int)) == {10, 25, 4}
