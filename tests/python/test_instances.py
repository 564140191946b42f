"""Instance isolation: two JointStateEstimator instances alive in one process (one shared
library, loaded once), with different parameters and stepped alternately, give bit for bit
what each gives alone. Global mutable state in the FMU (a shared filter, a shared
configuration, a shared random generator) would make them leak into each other.
"""

from __future__ import annotations

import numpy as np
import pytest

import qddot_fmpy as q

H = 1e-3
STEPS = 600
REFERENCE = q.REPO / "tests" / "reference"
OUTPUTS = [f"{b}[{i}]" for b in ("q_hat", "qd_hat", "qdd_hat", "q_std", "qd_std") for i in q.JOINTS]

PAIRS = {
    "ekf+kf": ({"estimator": "ekf"}, {"estimator": "kf"}),
    "ekf+ekf(sigma_a, encoder_lag)": (
        {"estimator": "ekf"},
        {"estimator": "ekf", "sigma_a": 0.2, "encoder_lag": 0.0},
    ),
    "fd_butterworth+fd": ({"estimator": "fd_butterworth"}, {"estimator": "fd"}),
}


@pytest.fixture(scope="module")
def measurements():
    data = q.read_csv(REFERENCE / "JointStateEstimator_in.csv")
    names = [n for n in data if n != "time"]
    return names, np.column_stack([data[n] for n in names])


def start(model, name, parameters):
    inst = model.instantiate(name)
    inst.fmu.setupExperiment(startTime=0.0)
    for p, v in parameters.items():
        inst.set(p, v)
    inst.fmu.enterInitializationMode()
    inst.fmu.exitInitializationMode()
    return inst


def step(inst, k, in_vrs, row):
    inst.fmu.setReal(in_vrs, list(row))
    inst.fmu.doStep(k * H, H)
    return inst.fmu.getReal(inst.vrs(OUTPUTS))


def run(model, specs, measurements):
    """Runs the instances of `specs` side by side (alternating steps); outputs per instance."""
    names, table = measurements
    insts = [start(model, f"est{j}", p) for j, p in enumerate(specs)]
    out = [[] for _ in insts]
    try:
        in_vrs = insts[0].vrs(names)
        for k in range(STEPS):
            for j, inst in enumerate(insts):
                out[j].append(step(inst, k, in_vrs, table[k]))
    finally:
        for inst in insts:
            inst.fmu.terminate()
            inst.fmu.freeInstance()
    return [np.array(o) for o in out]


@pytest.mark.parametrize("pair", list(PAIRS))
def test_two_instances_give_what_each_gives_alone(models, measurements, pair):
    a_params, b_params = PAIRS[pair]
    model = models[q.ESTIMATOR]
    (alone_a,) = run(model, [a_params], measurements)
    (alone_b,) = run(model, [b_params], measurements)
    together_a, together_b = run(model, [a_params, b_params], measurements)
    assert not np.array_equal(alone_a, alone_b), "the two parameter sets give the same result"
    np.testing.assert_array_equal(together_a, alone_a, err_msg=f"{pair}: first instance")
    np.testing.assert_array_equal(together_b, alone_b, err_msg=f"{pair}: second instance")


def test_freeing_one_instance_leaves_the_other_intact(models, measurements):
    """Free the first instance halfway; the second continues as if alone."""
    names, table = measurements
    model = models[q.ESTIMATOR]
    (alone,) = run(model, [{"estimator": "kf"}], measurements)
    a = start(model, "a", {"estimator": "ekf"})
    b = start(model, "b", {"estimator": "kf"})
    in_vrs = a.vrs(names)
    out = []
    try:
        for k in range(STEPS):
            if k < STEPS // 2:
                step(a, k, in_vrs, table[k])
            elif k == STEPS // 2:
                a.fmu.terminate()
                a.fmu.freeInstance()
            out.append(step(b, k, in_vrs, table[k]))
    finally:
        b.fmu.terminate()
        b.fmu.freeInstance()
    np.testing.assert_array_equal(np.array(out), alone)
