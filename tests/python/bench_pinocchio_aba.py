"""Times Pinocchio's ABA on a URDF over given states, for `fmu-src/robot/benches/aba_vs_pinocchio.rs`.

Usage:
  python bench_pinocchio_aba.py --print-urdf               # the Panda URDF of example-robot-data
  python bench_pinocchio_aba.py URDF STATES.json [REPEATS]

STATES.json: {"joint_names": [...], "q": [[...]...], "qd": [...], "tau": [...], "qdd": [...]}
(`qdd`, our ABA's results, optional: checked against Pinocchio's before timing). Movable joints
not in `joint_names` (the Panda's fingers) are locked at 0 with `pin.buildReducedModel`.

Prints `PINOCCHIO <key> <value>` lines:
  version, states, max_rel_diff (Pinocchio vs our q̈ on the states),
  aba_us           pin.aba(model, data, q, v, tau) per call, from a Python loop over the states
                   (best of 7 repetitions): includes the Python loop, Boost.Python dispatch, the
                   numpy -> Eigen conversion of 3 vectors and the result's conversion back;
  loop_us          the same Python loop calling nothing (tuple unpacking only);
  integrate_us     pin.integrate(model, q, v) per call, same loop: a bound call with similar
                   argument/result conversion doing ~n flops, our estimate of the per-call
                   overhead; `aba_us - integrate_us` estimates ABA's C++ time.
"""

from __future__ import annotations

import importlib.metadata
import json
import sys
import time
from pathlib import Path

import numpy as np
import pinocchio as pin


def panda_urdf() -> Path:
    dist = importlib.metadata.distribution("example-robot-data")
    for f in dist.files or []:
        if str(f).endswith("panda_description/urdf/panda.urdf"):
            return Path(str(dist.locate_file(f)))
    raise SystemExit("example-robot-data has no panda_description/urdf/panda.urdf")


def best_per_call(fn, calls: int, repeats: int = 7) -> float:
    """Best of `repeats` runs of `fn()` (which makes `calls` calls), microseconds per call."""
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best / calls * 1e6


def main() -> None:
    if sys.argv[1:] == ["--print-urdf"]:
        print(panda_urdf())
        return
    urdf, states_path = sys.argv[1], sys.argv[2]
    repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 20
    with open(states_path, encoding="utf-8") as f:
        st = json.load(f)
    full = pin.buildModelFromUrdf(urdf)
    names = st["joint_names"]
    lock = [j for j in range(1, full.njoints) if full.names[j] not in names]
    model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
    assert list(model.names)[1:] == names, (list(model.names), names)
    assert model.nq == model.nv == len(names), "revolute joints only (nq = nv) for this bench"
    model.gravity = pin.Motion(np.array([0.0, 0.0, -9.81]), np.zeros(3))
    model.armature = np.zeros(model.nv)
    data = model.createData()
    states = [(np.array(q), np.array(v), np.array(t)) for q, v, t in zip(st["q"], st["qd"], st["tau"])]
    print(f"PINOCCHIO version {pin.__version__}")
    print(f"PINOCCHIO states {len(states)}")
    if "qdd" in st:
        diff = 0.0
        for (q, v, t), ours in zip(states, st["qdd"]):
            theirs = pin.aba(model, data, q, v, t)
            diff = max(diff, float(np.linalg.norm(theirs - ours) / max(1.0, np.linalg.norm(theirs))))
        print(f"PINOCCHIO max_rel_diff {diff:.3e}")
    calls = len(states) * repeats
    aba, integrate = pin.aba, pin.integrate

    def run_aba() -> None:
        for _ in range(repeats):
            for q, v, t in states:
                aba(model, data, q, v, t)

    def run_loop() -> None:
        for _ in range(repeats):
            for q, v, t in states:
                pass

    def run_integrate() -> None:
        for _ in range(repeats):
            for q, v, t in states:
                integrate(model, q, v)

    print(f"PINOCCHIO aba_us {best_per_call(run_aba, calls):.4f}")
    print(f"PINOCCHIO loop_us {best_per_call(run_loop, calls):.4f}")
    print(f"PINOCCHIO integrate_us {best_per_call(run_integrate, calls):.4f}")


if __name__ == "__main__":
    main()
