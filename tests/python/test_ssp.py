"""target/fmu/default.ssp under two foreign SSP masters, fmpy.ssp and libcosim, compared
with the Rust harness (``harness run``, Gauss–Seidel by default, ``--jacobi``).

Documented step orders (see harness/src/master.rs and the fmpy.ssp / libcosim sources):

* harness, default: Gauss–Seidel: a consumer sees its producer's output of the END of the
  current step (t_{k+1}).
* harness ``--jacobi``, libcosim's fixed-step algorithm, fmpy.ssp: Jacobi: a consumer sees the
  producer's output at the START of the step (t_k), one communication step older.
* fmpy.ssp (0.3.32) in addition: every connector value starts at 0.0, so in the first step
  every input is 0 instead of the producer's initial output; nothing is exchanged during
  initialization; time accumulates (``time += h``); row k is labelled with the start of the
  step it follows. It also ignores the SSD's ParameterBindings, cannot set String variables
  (default.ssp binds none: its choices are Enumerations, bound as ``ssv:Integer``, which
  fmpy.ssp sets with ``setInteger``) and matches parameter names by prefix without the dot
  (instance ``fd`` takes ``fd_butterworth.estimator``); here the bindings are passed as its
  ``parameter_set`` argument and those defects are patched around, nothing else.

Comparisons:

* the Python master (qddot_fmpy.Master, Jacobi) ↔ harness --jacobi: bit for bit;
* libcosim ↔ harness --jacobi: 1e-8 of each signal's range (positions 1e-12);
* fmpy.ssp ↔ the Python master replaying fmpy.ssp's documented order: 1e-9 relative, which
  shows the whole fmpy.ssp ↔ harness --jacobi difference comes from that order;
* fmpy.ssp ↔ harness --jacobi: the zero-start transient is measured and must decay;
* Gauss–Seidel ↔ Jacobi: the delay is measured and must be one communication step per
  connection (plant 1, estimators 2), not hidden.

The fmpy.ssp and libcosim runs record only SSP connectors, so the system is a copy of
default.ssp with extra (unconnected) output connectors for the plant's truth and the
estimates; the harness runs the same copy.
"""

from __future__ import annotations

import subprocess
import sys
from contextlib import contextmanager

import numpy as np
import pytest

import qddot_fmpy as q

STOP = 2.0
H = 1e-3
N = round(STOP / H)

EXTRA_OUTPUTS = {
    "plant": [f"{b}[{i}]" for b in ("q", "qd", "qdd") for i in q.JOINTS],
    **{e: [f"{b}[{i}]" for b in ("q_hat", "qd_hat", "qdd_hat") for i in q.JOINTS] for e in q.ESTIMATORS},
}
CONNECTED_OUTPUTS = {
    "trajectory": [f"{b}[{i}]" for b in ("q_d", "qd_d", "qdd_d") for i in q.JOINTS],
    "plant": [f"q_meas[{i}]" for i in q.JOINTS] + [f"acc[{i}].{a}" for i in q.JOINTS for a in "xyz"],
}
COMPARED = [
    f"{inst}.{v}"
    for d in (CONNECTED_OUTPUTS, EXTRA_OUTPUTS)
    for inst, vs in d.items()
    for v in vs
]


def group(name: str) -> str:
    """``ekf.qdd_hat[3]`` → ``ekf.qdd_hat``; ``plant.acc[2].x`` → ``plant.acc``."""
    inst, var = name.split(".", 1)
    return f"{inst}.{var.split('[')[0]}"


def max_rel(a: np.ndarray, b: np.ndarray) -> float:
    """max |a − b| relative to |b|, floored at 1e-3 of max |b| (zero crossings)."""
    scale = np.maximum(np.abs(b), np.max(np.abs(b)) * 1e-3 + 1e-300)
    return float(np.max(np.abs(a - b) / scale))


@pytest.fixture(scope="module")
def system(packed, tmp_path_factory):
    return q.ssp_with_output_connectors(
        packed["default.ssp"], tmp_path_factory.mktemp("ssp"), EXTRA_OUTPUTS
    )


@pytest.fixture(scope="module")
def harness_jacobi(system, tmp_path_factory):
    return q.run_harness(system[1], tmp_path_factory.mktemp("hj"), "--stop-time", str(STOP), "--jacobi")


@pytest.fixture(scope="module")
def harness_gs(system, tmp_path_factory):
    return q.run_harness(system[1], tmp_path_factory.mktemp("hg"), "--stop-time", str(STOP))


#: libcosim (libcosimpy 0.0.6) ignores FMI 2.0 Enumeration variables ("Enumeration variable type
#: not supported, variable … will be ignored"): every instance keeps its Enumerations' start
#: values, so all four estimator instances run the default `ekf`. The harness runs that same
#: configuration for the libcosim comparisons.
AS_LIBCOSIM = [a for e in q.ESTIMATORS if e != "ekf" for a in ("--param", f"{e}.estimator=ekf")]


@pytest.fixture(scope="module")
def harness_jacobi_as_libcosim(system, tmp_path_factory):
    return q.run_harness(
        system[1], tmp_path_factory.mktemp("hjl"), "--stop-time", str(STOP), "--jacobi", *AS_LIBCOSIM
    )


@pytest.fixture(scope="module")
def harness_gs_as_libcosim(system, tmp_path_factory):
    return q.run_harness(system[1], tmp_path_factory.mktemp("hgl"), "--stop-time", str(STOP), *AS_LIBCOSIM)


def test_extra_connectors_change_nothing(harness_gs, harness_default_gs):
    for name in COMPARED:
        np.testing.assert_array_equal(harness_gs[name], harness_default_gs[name], err_msg=name)


def test_python_jacobi_master_equals_harness_jacobi(models, packed, harness_jacobi):
    """The harness's --jacobi follows its documented order: the Python master in Jacobi order
    (qddot_fmpy.Master) gives the same numbers, bit for bit."""
    components = q.default_components(packed["default.ssp"])
    record = {i: CONNECTED_OUTPUTS.get(i, []) + EXTRA_OUTPUTS.get(i, []) for i in components}
    master = q.Master(models, components, q.default_connections(), record, order="jacobi")
    try:
        t, cols = master.run(STOP, H)
    finally:
        master.free()
    np.testing.assert_array_equal(t, harness_jacobi["time"])
    for name in COMPARED:
        np.testing.assert_array_equal(cols[name], harness_jacobi[name], err_msg=name)


# --------------------------------------------------------------------------------------------
# libcosim (subprocess)


@pytest.fixture(scope="module")
def libcosim(system, tmp_path_factory):
    out = tmp_path_factory.mktemp("libcosim") / "results.csv"
    script = q.REPO / "tests" / "python" / "run_libcosim.py"
    p = subprocess.run(
        [sys.executable, str(script), str(system[0]), str(STOP), str(H), str(out), *COMPARED],
        capture_output=True, text=True, timeout=600,
    )
    assert p.returncode == 0, (
        f"libcosim exited with {p.returncode} (negative: killed by signal {-p.returncode})\n"
        f"{p.stdout[-3000:]}\n{p.stderr[-3000:]}"
    )
    return q.read_csv(out)


def test_libcosim_ignores_enumerations_so_every_estimator_runs_ekf(libcosim, harness_jacobi):
    """The limitation the comparisons below work around, checked so that it is noticed when
    libcosim starts setting Enumerations: its kf instance gives the ekf's numbers, the harness's
    does not."""
    for i in q.JOINTS:
        np.testing.assert_array_equal(libcosim[f"kf.qdd_hat[{i}]"], libcosim[f"ekf.qdd_hat[{i}]"])
    assert not np.array_equal(harness_jacobi["kf.qdd_hat[1]"], harness_jacobi["ekf.qdd_hat[1]"])


def test_libcosim_equals_harness_jacobi(libcosim, harness_jacobi_as_libcosim):
    """Both Jacobi. libcosim records from t_1 (its first step() also initializes). Its time is
    integer nanoseconds, converted to the double t and h it passes to doStep, which differ from
    the harness's t0 + k·h by an ulp now and then; positions agree to ~1e-15, accelerations (the
    stiff joint springs amplify those ulps) to a few 1e-9 of their range."""
    lc, hj = libcosim, harness_jacobi_as_libcosim
    assert len(lc["time"]) == N
    np.testing.assert_allclose(lc["time"], hj["time"][1:], rtol=0, atol=1e-12)
    worst = {}
    for name in COMPARED:
        b = hj[name][1:]
        d = float(np.max(np.abs(lc[name] - b)) / (np.max(np.abs(b)) + 1e-300))
        worst[group(name)] = max(worst.get(group(name), 0.0), d)
    print("\nlibcosim vs harness --jacobi, max |difference| / max |value| per variable:")
    for g, d in worst.items():
        print(f"  {g:24s} {d:.1e}")
    bad = {g: d for g, d in worst.items() if d > 1e-8}
    assert not bad, f"libcosim differs from harness --jacobi by more than 1e-8 of the range: {bad}"
    for g in ("plant.q", "ekf.q_hat", "kf.q_hat", "trajectory.q_d"):
        assert worst[g] < 1e-12, (g, worst[g])


# --------------------------------------------------------------------------------------------
# fmpy.ssp


@contextmanager
def fmpy_ssp_patched():
    """fmpy.ssp.simulation with String parameters and exact instance-name matching."""
    import fmpy.ssp.simulation as S

    saved = S.set_value, S.set_parameters
    original_set_value = S.set_value

    def set_value(component, name, value):
        v = component.variables[name]
        if v.type == "String":
            component.fmu.setString([v.valueReference], [str(value)])
        elif v.type in ("Integer", "Enumeration"):
            original_set_value(component, name, int(value))
        else:
            original_set_value(component, name, value)

    def set_parameters(component, parameter_set):
        for p in parameter_set.parameters:
            inst, _, var = p.name.partition(".")
            if inst == component.name:
                set_value(component, var, p.value)

    S.set_value, S.set_parameters = set_value, set_parameters
    try:
        yield S
    finally:
        S.set_value, S.set_parameters = saved


def bindings_as_parameter_set(ssp):
    from fmpy.ssp.ssd import Parameter, ParameterSet

    ps = ParameterSet(name="bindings")
    for inst, params in q.ssd_parameters(ssp).items():
        for k, v in params.items():
            p = Parameter(name=f"{inst}.{k}")
            p.value = v
            ps.parameters.append(p)
    return ps


@pytest.fixture(scope="module")
def fmpy_ssp(system):
    with fmpy_ssp_patched() as S:
        res = S.simulate_ssp(
            str(system[1]), stop_time=STOP, step_size=H,
            parameter_set=bindings_as_parameter_set(system[1]),
        )
    return {n: res[n] for n in res.dtype.names}


@pytest.fixture(scope="module")
def python_like_fmpy_ssp(models, packed):
    components = q.default_components(packed["default.ssp"])
    record = {i: CONNECTED_OUTPUTS.get(i, []) + EXTRA_OUTPUTS.get(i, []) for i in components}
    master = q.Master(models, components, q.default_connections(), record, order="jacobi")
    try:
        return master.run_like_fmpy_ssp(STOP, H)
    finally:
        master.free()


def test_fmpy_ssp_follows_its_documented_step_order(fmpy_ssp, python_like_fmpy_ssp):
    labels, mine = python_like_fmpy_ssp
    np.testing.assert_array_equal(fmpy_ssp["time"], labels)
    assert len(labels) == N + 1, "accumulated time: 2001 steps of 1 ms to pass 2 s"
    worst = max((max_rel(fmpy_ssp[n], mine[n]), n) for n in COMPARED)
    print(f"\nfmpy.ssp vs its documented order replayed in Python: worst {worst[0]:.2e} ({worst[1]})")
    assert worst[0] <= 1e-9, worst


WINDOWS = [(0.0, 0.1), (0.1, 0.5), (0.5, 1.0), (1.0, 1.5), (1.5, 2.0)]


def test_fmpy_ssp_vs_harness_jacobi_zero_start_transient_decays(fmpy_ssp, harness_jacobi):
    """fmpy.ssp row k (label t_k) holds the values at t_{k+1}: harness row k+1. The first step
    with zero inputs (q_d = 0 against a home posture of up to 1.3 rad; acc = 0) kicks the plant
    and the estimators; the difference must die out (max abs difference per window)."""
    hj = harness_jacobi
    t = hj["time"][1 : N + 1]
    table = {}
    for name in COMPARED:
        d = np.abs(fmpy_ssp[name][:N] - hj[name][1 : N + 1])
        g = group(name)
        row = table.setdefault(g, [0.0] * len(WINDOWS))
        for j, (a, b) in enumerate(WINDOWS):
            sel = (t > a) & (t <= b)
            row[j] = max(row[j], float(np.max(d[sel])))
    print("\nfmpy.ssp vs harness --jacobi, max |difference| per window [s]:")
    print("  " + " " * 24 + "".join(f"{f'({a},{b}]':>11s}" for a, b in WINDOWS))
    for g, row in table.items():
        print(f"  {g:24s}" + "".join(f"{x:11.2e}" for x in row))
    # the trajectory has no inputs: only its time grid differs (accumulated vs t0 + k·h)
    for g in ("trajectory.q_d", "trajectory.qd_d", "trajectory.qdd_d"):
        assert max(table[g]) < 1e-9, (g, table[g])
    # the transient decays by orders of magnitude, down to a small residue in the last window
    last_bound = {
        "plant.q": 1e-8, "plant.qd": 1e-6, "plant.qdd": 1e-3, "plant.q_meas": 1e-8, "plant.acc": 1e-4,
    }
    for g, row in table.items():
        if g.startswith("trajectory."):
            continue
        assert row[-1] < 1e-3 * max(row), (g, row)
        if g in last_bound:
            assert row[-1] < last_bound[g], (g, row)


# --------------------------------------------------------------------------------------------
# Gauss–Seidel vs Jacobi: the one-step delay per connection


def best_lag(jacobi: np.ndarray, gs: np.ndarray, lags=range(-1, 5), skip=200):
    """The lag L (in steps) minimising RMS(jacobi[k] − gs[k − L]) over k ≥ skip, and the RMS
    for every lag."""
    n = len(gs)
    err = {}
    for L in lags:
        k = np.arange(skip, n + min(0, L))
        err[L] = float(np.sqrt(np.mean((jacobi[k] - gs[k - L]) ** 2)))
    return min(err, key=err.get), err


@pytest.mark.parametrize(
    "jacobi_source", ["harness_jacobi", "libcosim"],
)
def test_gauss_seidel_to_jacobi_is_one_step_per_connection(request, jacobi_source):
    """trajectory → plant is one connection: the Jacobi plant follows the Gauss–Seidel plant
    one step later; trajectory → plant → estimator is two: the estimates lag two steps. The
    trajectory itself (no inputs) does not lag. Measured on smooth signals: the truth q, qd
    and the filtered q_hat of ekf and kf. (Noise-dominated signals, q_meas or a velocity
    estimate, show lag 0 or 1 instead: the encoder noise is drawn per plant step, so it is
    aligned with the plant's own step, not delayed with the reference.)"""
    j = request.getfixturevalue(jacobi_source)
    # libcosim runs every estimator as ekf (AS_LIBCOSIM), and has no t0 row.
    harness_gs = request.getfixturevalue(
        "harness_gs_as_libcosim" if jacobi_source == "libcosim" else "harness_gs"
    )
    offset = 1 if jacobi_source == "libcosim" else 0
    g = {n: harness_gs[n][offset:] for n in COMPARED}
    expected = {"trajectory.q_d": 0, "plant.q": 1, "plant.qd": 1, "ekf.q_hat": 2, "kf.q_hat": 2}
    print(f"\n{jacobi_source} vs harness (Gauss–Seidel): RMS difference per lag, joint 2")
    found = {}
    for base, lag in expected.items():
        for i in q.JOINTS:
            name = f"{base}[{i}]"
            L, err = best_lag(j[name], g[name])
            found.setdefault(base, set()).add(L)
            if i == 2:
                print(f"  {name:24s} best lag {L}: " + ", ".join(f"{k}:{v:.2e}" for k, v in err.items()))
            if base.startswith("plant."):
                # the Jacobi plant at step k gets q_d(t_k), as the Gauss–Seidel plant did at
                # step k − 1, and its dynamics do not depend on t: exactly one step late
                scale = np.max(np.abs(g[name]))
                assert err[1] <= 1e-9 * scale, (name, err)
            elif lag > 0:
                assert err[lag] < 0.5 * err[0], (name, err)
    assert {b: {v} for b, v in expected.items()} == found, found
