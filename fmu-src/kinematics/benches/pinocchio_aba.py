"""Times Pinocchio's ABA (and RNEA, CRBA, FK) on a chain given as the JSON of `kinematics::Chain`.

Usage: python pinocchio_aba.py MODEL.json [ITERATIONS]
       (the `dynamics` bench writes the Panda's JSON and runs this when QDDOT_PYTHON is set)

Prints one line per algorithm, `PINOCCHIO <name> <microseconds per call>`, each the best of
7 repetitions of a Python loop. The figures include the Python -> C++ call overhead
(Boost.Python dispatch and numpy -> Eigen argument conversion), also printed as
`PINOCCHIO call_overhead <us>` measured on a trivial bound call with one model argument.
"""

from __future__ import annotations

import json
import sys
import timeit

import numpy as np
import pinocchio as pin


def rx(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rz(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def build(chain: dict) -> pin.Model:
    model = pin.Model()
    model.gravity = pin.Motion(np.array(chain["gravity"], dtype=float), np.zeros(3))
    parent = 0
    for i, (j, link) in enumerate(zip(chain["joints"], chain["links"])):
        # Modified DH Rx(alpha) Tx(a) Rz(q + offset) Tz(d); Rz and Tz commute.
        placement = pin.SE3(rx(j["alpha"]) @ rz(j["theta_offset"]), rx(j["alpha"]) @ np.array([j["a"], 0.0, j["d"]]))
        parent = model.addJoint(parent, pin.JointModelRZ(), placement, f"joint{i + 1}")
        inertia_com = np.array(link["inertia_com"], dtype=float).reshape(3, 3, order="F")
        model.appendBodyToJoint(parent, pin.Inertia(link["mass"], np.array(link["com"]), inertia_com), pin.SE3.Identity())
    return model


def best_us(fn, number: int) -> float:
    return min(timeit.repeat(fn, number=number, repeat=7)) / number * 1e6


def main() -> None:
    with open(sys.argv[1], encoding="utf-8") as f:
        chain = json.load(f)
    number = int(sys.argv[2]) if len(sys.argv) > 2 else 20000
    model = build(chain)
    data = model.createData()
    rng = np.random.default_rng(7)
    q = rng.uniform(-1.0, 1.0, model.nq)
    v = rng.uniform(-1.0, 1.0, model.nv)
    a = rng.uniform(-1.0, 1.0, model.nv)
    tau = rng.uniform(-5.0, 5.0, model.nv)
    print(f"PINOCCHIO version {pin.__version__}")
    print(f"PINOCCHIO aba {best_us(lambda: pin.aba(model, data, q, v, tau), number):.4f}")
    print(f"PINOCCHIO rnea {best_us(lambda: pin.rnea(model, data, q, v, a), number):.4f}")
    print(f"PINOCCHIO crba {best_us(lambda: pin.crba(model, data, q), number):.4f}")
    print(f"PINOCCHIO fk_acc {best_us(lambda: pin.forwardKinematics(model, data, q, v, a), number):.4f}")
    print(f"PINOCCHIO call_overhead {best_us(lambda: pin.neutral(model), number):.4f}")


if __name__ == "__main__":
    main()
