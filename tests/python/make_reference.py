"""Regenerates the golden input files of tests/reference/ (see tests/reference/README.md).

    .venv/bin/python tests/python/make_reference.py

* ``FlexibleJointArm_in.csv``: written from formulas (no FMU involved): the desired posture
  moves linearly from the plant's initial posture to a target in 0.5 s (``qd_d`` the slope,
  a step back to 0 at 0.5 s written as a repeated time row), then holds until 3 s;
  ``qdd_d = tau_ext = 0``.
* ``JointStateEstimator_in.csv`` and ``JointStateEstimator_truth.csv``: 1.5 s of the plant's
  measurements (encoder link position ``q_meas[i]``, accelerometers ``acc[i].x|y|z``) and of
  its true ``q, qd, qdd``, recorded every 1 ms from JointTrajectory (multisine, seed 1, ramp
  0.25 s) → FlexibleJointArm (seed 1) stepped by the Gauss–Seidel master of
  ``qddot_fmpy.Master``. Needs target/fmu (``cargo run --release -p harness -- pack``).

Both follow the Reference-FMUs / cross-check CSV convention: comma-separated, quoted headers
equal to the FMU's input names, the time column first.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import qddot_fmpy as q  # noqa: E402

REFERENCE = q.REPO / "tests" / "reference"

#: Initial link posture of FlexibleJointArm (its `initial_q[i]` start values).
PLANT_INITIAL_Q = (0.0, 0.6, 0.0, -1.3, 0.0, 0.9, 0.0)
#: Held target of FlexibleJointArm_in.csv, relative to the initial posture.
PLANT_TARGET_DELTA = (0.3, -0.2, 0.25, 0.2, -0.3, 0.2, 0.4)
PLANT_RAMP = 0.5
PLANT_STOP = 3.0

ESTIMATOR_STOP = 1.5
ESTIMATOR_STEP = 1e-3
TRAJECTORY_PARAMETERS = {"mode": "multisine", "seed": 1, "multisine.ramp_duration": 0.25}
PLANT_PARAMETERS = {"seed": 1, "robot": "table_one"}


def _fmt(x: float) -> str:
    return format(float(x), ".12g")


def write_rows(path: Path, header: list[str], rows) -> None:
    with open(path, "w", newline="") as f:
        f.write(",".join(f'"{h}"' for h in header) + "\n")
        for r in rows:
            f.write(",".join(_fmt(x) for x in r) + "\n")


def plant_input_header() -> list[str]:
    return ["time"] + [f"{b}[{i}]" for b in ("q_d", "qd_d", "qdd_d", "tau_ext") for i in q.JOINTS]


def plant_input_rows() -> list[list[float]]:
    q0 = np.array(PLANT_INITIAL_Q)
    dq = np.array(PLANT_TARGET_DELTA)
    slope = dq / PLANT_RAMP
    zero = np.zeros(7)

    def row(t, qd, vel):
        return [t, *qd, *vel, *zero, *zero]

    return [
        row(0.0, q0, slope),
        row(PLANT_RAMP, q0 + dq, slope),
        row(PLANT_RAMP, q0 + dq, zero),  # repeated time: a step of qd_d back to 0
        row(PLANT_STOP, q0 + dq, zero),
    ]


def estimator_input_names() -> list[str]:
    return [f"q_meas[{i}]" for i in q.JOINTS] + [
        f"acc[{i}].{a}" for a in "xyz" for i in q.JOINTS
    ]


def truth_names() -> list[str]:
    return [f"{b}[{i}]" for b in ("q", "qd", "qdd") for i in q.JOINTS]


def record_plant_motion(fmus: dict | None = None):
    """(time, measurements, truth) of trajectory → plant, every ESTIMATOR_STEP; ``fmus``: model
    name → .fmu path (default: target/fmu)."""
    fmus = fmus or {}
    models = {m: q.Model.load(fmus.get(m, q.fmu_path(m))) for m in (q.TRAJECTORY, q.PLANT)}
    components = {
        "trajectory": (q.TRAJECTORY, TRAJECTORY_PARAMETERS),
        "plant": (q.PLANT, PLANT_PARAMETERS),
    }
    connections = [c for c in q.default_connections() if c[2] == "plant"]
    record = {"plant": estimator_input_names() + truth_names()}
    master = q.Master(models, components, connections, record)
    try:
        t, cols = master.run(ESTIMATOR_STOP, ESTIMATOR_STEP)
    finally:
        master.free()
        for m in models.values():
            m.cleanup()
    meas = np.column_stack([cols[f"plant.{n}"] for n in estimator_input_names()])
    truth = np.column_stack([cols[f"plant.{n}"] for n in truth_names()])
    return t, meas, truth


def write_estimator_files(folder: Path, fmus: dict | None = None) -> None:
    """``JointStateEstimator_in.csv`` and ``JointStateEstimator_truth.csv`` into ``folder``,
    recorded from ``fmus`` (default: target/fmu)."""
    folder.mkdir(parents=True, exist_ok=True)
    t, meas, truth = record_plant_motion(fmus)
    write_rows(
        folder / "JointStateEstimator_in.csv",
        ["time", *estimator_input_names()],
        np.column_stack([t, meas]),
    )
    write_rows(
        folder / "JointStateEstimator_truth.csv",
        ["time", *truth_names()],
        np.column_stack([t, truth]),
    )


def main() -> None:
    REFERENCE.mkdir(parents=True, exist_ok=True)
    write_rows(REFERENCE / "FlexibleJointArm_in.csv", plant_input_header(), plant_input_rows())
    write_estimator_files(REFERENCE)
    for name in ("FlexibleJointArm_in.csv", "JointStateEstimator_in.csv", "JointStateEstimator_truth.csv"):
        print(REFERENCE / name)


if __name__ == "__main__":
    main()
