"""FMU state through fmpy: fmi2GetFMUstate / fmi2SetFMUstate in one process, and
fmi2SerializeFMUstate / fmi2DeSerializeFMUstate across two processes.

For each FMU: run to mid-run, take the state, continue (A), restore, continue again (B): A and
B must be bit-identical. Every output is compared, including the plant's noisy sensors, so the
random generators must be part of the state. Across processes a subprocess (this file run as a
script) runs to mid-run with non-default parameters, writes the serialized state and its own
continuation to files; this process restores the bytes into a fresh instance that has the
default parameters, and continues.

A restore that did nothing would continue from the end of A instead, and a state missing a
random generator or a filter would give different sensors: both fail.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import qddot_fmpy as q

H = 1e-3
MID = 300  # steps before the state is taken
MORE = 300  # steps of each continuation
REFERENCE = q.REPO / "tests" / "reference"

#: Non-default parameters for the cross-process test (and the defaults, `{}`).
PARAMETERS = {
    q.TRAJECTORY: {"seed": 3, "multisine.ramp_duration": 0.1},
    q.PLANT: {"seed": 7, "K[2]": 5000.0, "encoder.noise_lsb": 5.0},
    q.ESTIMATOR: {"estimator": "ekf", "sigma_a": 0.08},
}


def inputs_for(model: str):
    """Per-step input (names, function k → values) for a standalone run of `model`."""
    if model == q.PLANT:
        names = [f"q_d[{i}]" for i in q.JOINTS]
        target = np.array([0.2, 0.8, -0.1, -1.1, 0.2, 1.0, 0.3])
        home = np.array([0.0, 0.6, 0.0, -1.3, 0.0, 0.9, 0.0])

        def values(k):
            s = min(1.0, k * H / 0.3)  # ramp to the target in 0.3 s, then hold
            return list(home + s * (target - home))

        return names, values
    if model == q.ESTIMATOR:
        data = q.read_csv(REFERENCE / "JointStateEstimator_in.csv")
        names = [n for n in data if n != "time"]
        table = np.column_stack([data[n] for n in names])
        return names, lambda k: list(table[k])
    return [], None


def start(model: q.Model, parameters: dict, name: str = "state") -> q.Instance:
    inst = model.instantiate(name)
    inst.fmu.setupExperiment(startTime=0.0)
    for p, v in parameters.items():
        inst.set(p, v)
    inst.fmu.enterInitializationMode()
    inst.fmu.exitInitializationMode()
    return inst


def drive(inst: q.Instance, k0: int, k1: int) -> np.ndarray:
    """Steps k0..k1−1 (t_k = k·h) with the model's inputs; every output after every step."""
    names, values = inputs_for(inst.model.identifier)
    in_vrs = inst.vrs(names)
    out_vrs = inst.vrs(inst.model.names("output"))
    types = [inst.model.variables[n].type for n in inst.model.names("output")]
    out_real = [vr for vr, t in zip(out_vrs, types) if t == "Real"]
    out_int = [vr for vr, t in zip(out_vrs, types) if t in ("Integer", "Enumeration")]
    out_bool = [vr for vr, t in zip(out_vrs, types) if t == "Boolean"]
    assert len(out_real) + len(out_int) + len(out_bool) == len(out_vrs), set(types)
    rows = []
    for k in range(k0, k1):
        if in_vrs:
            inst.fmu.setReal(in_vrs, values(k))
        inst.fmu.doStep(k * H, H)
        row = list(inst.fmu.getReal(out_real))
        if out_int:
            row += [float(x) for x in inst.fmu.getInteger(out_int)]
        if out_bool:
            row += [float(x) for x in inst.fmu.getBoolean(out_bool)]
        rows.append(row)
    return np.array(rows)


def assert_bit_identical(a: np.ndarray, b: np.ndarray, what: str) -> None:
    assert a.shape == b.shape, (a.shape, b.shape)
    same = a.view(np.uint64) == b.view(np.uint64)
    if not np.all(same):
        r, c = np.argwhere(~same)[0]
        raise AssertionError(f"{what}: first difference at step {r}, output {c}: {a[r, c]!r} vs {b[r, c]!r}")


@pytest.mark.parametrize("model", q.MODELS)
def test_get_set_state_continuations_are_bit_identical(models, model):
    inst = start(models[model], {})
    try:
        drive(inst, 0, MID)
        state = inst.fmu.getFMUstate()
        a = drive(inst, MID, MID + MORE)
        inst.fmu.setFMUstate(state)
        b = drive(inst, MID, MID + MORE)
        inst.fmu.freeFMUstate(state)
    finally:
        inst.fmu.terminate()
        inst.fmu.freeInstance()
    assert np.max(np.abs(a[-1] - a[0])) > 0, "nothing moves: the test could not fail"
    assert_bit_identical(a, b, f"{model}: continuation after setFMUstate")


@pytest.mark.parametrize("model", q.MODELS)
def test_state_survives_serialization_into_another_process(models, model, tmp_path):
    state_file = tmp_path / "state.bin"
    cont_file = tmp_path / "continuation.npy"
    p = subprocess.run(
        [sys.executable, __file__, str(models[model].path), model,
         json.dumps(PARAMETERS[model]), str(state_file), str(cont_file)],
        capture_output=True, text=True, timeout=300, cwd=Path(__file__).parent,
    )
    assert p.returncode == 0, f"child exited with {p.returncode}\n{p.stdout}\n{p.stderr}"
    a = np.load(cont_file)
    blob = state_file.read_bytes()
    assert len(blob) > 0
    # A fresh instance here with the DEFAULT parameters: the bytes must carry everything the
    # FMU needs to continue, parameters included (FMI 2.0 §2.1.8: a copy of the internal state).
    inst = start(models[model], {}, "restored")
    try:
        state = inst.fmu.deSerializeFMUstate(blob)
        inst.fmu.setFMUstate(state)
        inst.fmu.freeFMUstate(state)
        b = drive(inst, MID, MID + MORE)
    finally:
        inst.fmu.terminate()
        inst.fmu.freeInstance()
    assert_bit_identical(a, b, f"{model}: continuation after deSerializeFMUstate in another process")


def child(fmu: str, model_name: str, parameters: str, state_file: str, cont_file: str) -> int:
    """Runs to MID with `parameters`, writes the serialized state, continues, saves outputs."""
    model = q.Model.load(Path(fmu))
    try:
        assert model.identifier == model_name
        inst = start(model, json.loads(parameters), "child")
        drive(inst, 0, MID)
        state = inst.fmu.getFMUstate()
        Path(state_file).write_bytes(inst.fmu.serializeFMUstate(state))
        inst.fmu.freeFMUstate(state)
        np.save(cont_file, drive(inst, MID, MID + MORE))
        inst.fmu.terminate()
        inst.fmu.freeInstance()
    finally:
        model.cleanup()
    return 0


if __name__ == "__main__":
    sys.exit(child(*sys.argv[1:6]))
