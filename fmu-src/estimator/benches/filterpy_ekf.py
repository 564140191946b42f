"""Time filterpy's ExtendedKalmanFilter on one joint of the paper's EKF chain.

The same problem as the Rust EKF per joint: state [q, qd, qdd, qddd] (constant jerk, exact
F and closed-form Q for white snap), measurement [q; accelerometer(3)] with the accelerometer
model of paper eq. 3 (upstream message fixed), analytic Jacobian. Also times the 7-state
variant with random-walk bias states. Prints one line per variant.

Run: cargo bench -p estimator --bench ekf (uses .venv/bin/python, made by .ci/setup)
or directly: .venv/bin/python fmu-src/estimator/benches/filterpy_ekf.py
"""

import math
import time

import numpy as np
from filterpy.kalman import ExtendedKalmanFilter

H_STEP = 1e-3
SNAP = 1e6
BIAS_DENSITY = 0.019
SIGMA_Q = 3 * 2 * math.pi / 65536
SIGMA_A = 0.054
Z = np.array([0.0, 0.0, 1.0])


def constant_jerk(h, s):
    f = np.array([[1, h, h * h / 2, h ** 3 / 6], [0, 1, h, h * h / 2], [0, 0, 1, h], [0, 0, 0, 1]])
    q = np.empty((4, 4))
    fact = [1, 1, 2, 6]
    for i in range(4):
        for j in range(4):
            p = 7 - i - j
            q[i, j] = s * h ** p / (fact[3 - i] * fact[3 - j] * p)
    return f, q


# Upstream message (frame i-1), joint twist and sensor point: fixed, typical magnitudes.
OMEGA_P = np.array([0.3, -0.2, 1.1])
OMEGA_DOT_P = np.array([2.0, 1.0, -3.0])
A_V = np.array([0.5, -9.81, 0.7])
ALPHA = math.pi / 2
RX_T = np.array([[1, 0, 0], [0, math.cos(ALPHA), math.sin(ALPHA)], [0, -math.sin(ALPHA), math.cos(ALPHA)]])
X_S = np.array([0.1, 0.0, 0.05])


def cross(a, b):
    """3-vector cross product (np.cross has a large per-call overhead on 3-vectors)."""
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def rot_in(q, v):
    u = RX_T @ v
    s, c = math.sin(q), math.cos(q)
    return np.array([c * u[0] + s * u[1], -s * u[0] + c * u[1], u[2]])


def model(x):
    q, qd, qdd = x[0], x[1], x[2]
    w, wd, al = rot_in(q, OMEGA_P), rot_in(q, OMEGA_DOT_P), rot_in(q, A_V)
    om = w + qd * Z
    omd = wd + qd * cross(w, Z) + qdd * Z
    return al + cross(omd, X_S) + cross(om, cross(om, X_S)), (w, wd, al, om)


def make(nx):
    def hx(x):
        x = np.ravel(x)  # filterpy keeps x as a column
        a, _ = model(x)
        b = x[4:7] if nx == 7 else 0.0
        return np.concatenate(([x[0]], a + b)).reshape(-1, 1)

    def jac(x):
        x = np.ravel(x)
        qd = x[1]
        _, (w, wd, al, om) = model(x)
        d = lambda v: np.array([v[1], -v[0], 0.0])
        dw, dwd, dal = d(w), d(wd), d(al)
        oxx = cross(om, X_S)
        domd = dwd + qd * cross(dw, Z)
        da_q = dal + cross(domd, X_S) + cross(dw, oxx) + cross(om, cross(dw, X_S))
        da_qd = cross(cross(w, Z), X_S) + cross(Z, oxx) + cross(om, cross(Z, X_S))
        da_qdd = cross(Z, X_S)
        hm = np.zeros((4, nx))
        hm[0, 0] = 1.0
        hm[1:4, 0], hm[1:4, 1], hm[1:4, 2] = da_q, da_qd, da_qdd
        if nx == 7:
            hm[1:4, 4:7] = np.eye(3)
        return hm

    ekf = ExtendedKalmanFilter(dim_x=nx, dim_z=4)
    f4, q4 = constant_jerk(H_STEP, SNAP)
    ekf.F = np.eye(nx)
    ekf.F[:4, :4] = f4
    ekf.Q = np.zeros((nx, nx))
    ekf.Q[:4, :4] = q4
    if nx == 7:
        ekf.Q[4:, 4:] = BIAS_DENSITY * H_STEP * np.eye(3)
    ekf.R = np.diag([SIGMA_Q ** 2, SIGMA_A ** 2, SIGMA_A ** 2, SIGMA_A ** 2])
    ekf.P = np.diag([1e-6, 1.0, 100.0, 1e5, 0.09, 0.09, 0.09][:nx])
    return ekf, hx, jac


def time_variant(nx, steps=5000, with_model=True):
    ekf, hx, jac = make(nx)
    if not with_model:
        # filterpy's own cost only: a fixed H, linear h(x) = H x.
        h_fixed = jac(np.array([0.2, 0.3, 1.0, 0.0, 0.0, 0.0, 0.0][:nx]))
        jac_used = lambda x: h_fixed
        hx_used = lambda x: h_fixed @ x
    else:
        jac_used, hx_used = jac, hx
    rng = np.random.default_rng(1)
    zs = []
    for k in range(steps):
        t = k * H_STEP
        x = np.zeros(nx)
        x[0], x[1], x[2] = 0.3 * math.sin(t), 0.3 * math.cos(t), -0.3 * math.sin(t)
        z = hx(x).ravel() + np.concatenate(([SIGMA_Q], [SIGMA_A] * 3)) * rng.standard_normal(4)
        zs.append(z.reshape(-1, 1))  # filterpy wants a column like its x
    for z in zs[:200]:  # warm-up
        ekf.predict()
        ekf.update(z, jac_used, hx_used)
    t0 = time.perf_counter()
    for z in zs:
        ekf.predict()
        ekf.update(z, jac_used, hx_used)
    return (time.perf_counter() - t0) / steps * 1e6


if __name__ == "__main__":
    for nx in (4, 7):
        for with_model in (True, False):
            us = time_variant(nx, with_model=with_model)
            what = "with the accelerometer model in numpy" if with_model else "filter only, fixed H"
            print(
                f"filterpy EKF ({nx} states, 4 measurements, {what}): {us:.1f} µs per joint "
                f"step, {7 * us:.0f} µs for 7 joints"
            )
