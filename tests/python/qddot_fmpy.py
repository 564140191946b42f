"""Shared helpers of the fmpy-based tests: where the packed FMUs are, a thin wrapper over
fmpy's low-level ``FMU2Slave`` that addresses variables by name, a Python co-simulation master
(Gauss–Seidel or Jacobi, written to the step order documented in ``harness/src/master.rs``), the
harness's CLI and its CSV format.

Nothing here imports the code under test: the FMUs are loaded as shared libraries through fmpy,
and the harness is run as a separate process.
"""

from __future__ import annotations

import csv
import os
import shutil
import subprocess
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

REPO = Path(__file__).resolve().parents[2]
VENV_BIN = REPO / ".venv" / "bin"
JOINTS = range(1, 8)

TRAJECTORY = "JointTrajectory"
PLANT = "FlexibleJointArm"
ESTIMATOR = "JointStateEstimator"
MODELS = (TRAJECTORY, PLANT, ESTIMATOR)
#: The estimator instances of the default system, each named after its `estimator` parameter.
ESTIMATORS = ("ekf", "kf", "fd_butterworth", "fd")
PACK_COMMAND = "cargo run --release -p harness -- pack"


def target_dir() -> Path:
    """The cargo target directory, as the harness finds it (``CARGO_TARGET_DIR`` or ``target``)."""
    t = os.environ.get("CARGO_TARGET_DIR")
    if t:
        p = Path(t)
        return p if p.is_absolute() else REPO / p
    return REPO / "target"


def fmu_dir() -> Path:
    """``target/fmu``, where ``harness pack`` writes the FMUs and ``default.ssp``."""
    return target_dir() / "fmu"


def fmu_path(model: str) -> Path:
    """``target/fmu/<model>.fmu``."""
    return fmu_dir() / f"{model}.fmu"


# --------------------------------------------------------------------------------------------
# variables by name


@dataclass
class Model:
    """One FMU, unpacked once: its model description and name → variable map."""

    path: Path
    description: object
    unzipdir: str
    variables: dict = field(default_factory=dict)

    @classmethod
    def load(cls, path: Path, unzipdir: str | None = None) -> "Model":
        md = read_model_description(str(path), validate=False)
        if unzipdir is None:
            unzipdir = extract(str(path))
        return cls(path, md, unzipdir, {v.name: v for v in md.modelVariables})

    @property
    def identifier(self) -> str:
        return self.description.coSimulation.modelIdentifier

    def names(self, causality: str) -> list[str]:
        """Names of the variables with this causality, in model-description order."""
        return [v.name for v in self.description.modelVariables if v.causality == causality]

    def instantiate(self, instance_name: str, logging_on: bool = False) -> "Instance":
        slave = FMU2Slave(
            guid=self.description.guid,
            unzipDirectory=self.unzipdir,
            modelIdentifier=self.identifier,
            instanceName=instance_name,
        )
        slave.instantiate(visible=False, loggingOn=logging_on)
        return Instance(self, instance_name, slave)

    def items(self, name: str) -> dict[str, int]:
        """The items of the Enumeration variable ``name``: item name → value."""
        return enumeration_items(self.variables[name])

    def item_value(self, name: str, item) -> int:
        """The value of the Enumeration ``name`` for ``item``: an item's name, or a value."""
        items = self.items(name)
        if isinstance(item, str) and item in items:
            return items[item]
        if isinstance(item, int) or (isinstance(item, str) and item.strip().lstrip("-").isdigit()):
            return int(item)
        raise ValueError(f"{name}: {item!r} is not one of {', '.join(items)}")

    def cleanup(self) -> None:
        shutil.rmtree(self.unzipdir, ignore_errors=True)


def enumeration_items(variable) -> dict[str, int]:
    """Item name → value of an fmpy Enumeration variable (its declared type's items)."""
    t = variable.declaredType
    return {i.name: int(i.value) for i in (t.items if t is not None else [])}


def fmu_items(fmu: Path, name: str) -> dict[str, int]:
    """The items (name → value) of the Enumeration variable ``name`` of the FMU ``fmu``."""
    md = read_model_description(str(fmu), validate=False)
    (v,) = [v for v in md.modelVariables if v.name == name]
    return enumeration_items(v)


class Instance:
    """An instantiated FMU2Slave addressed by variable names."""

    def __init__(self, model: Model, name: str, slave: FMU2Slave):
        self.model = model
        self.name = name
        self.fmu = slave

    def vrs(self, names) -> list[int]:
        return [self.model.variables[n].valueReference for n in names]

    def set(self, name: str, value) -> None:
        """Sets one variable of any type (Strings, Integers, Booleans, Reals; an Enumeration
        takes an item's name or its value)."""
        v = self.model.variables[name]
        vr = [v.valueReference]
        if v.type == "Real":
            self.fmu.setReal(vr, [float(value)])
        elif v.type == "Enumeration":
            self.fmu.setInteger(vr, [self.model.item_value(name, value)])
        elif v.type == "Integer":
            self.fmu.setInteger(vr, [int(value)])
        elif v.type == "Boolean":
            self.fmu.setBoolean(vr, [bool(value)])
        elif v.type == "String":
            self.fmu.setString(vr, [str(value)])
        else:  # pragma: no cover
            raise TypeError(f"{name}: unsupported type {v.type}")

    def get_real(self, names) -> list[float]:
        return self.fmu.getReal(self.vrs(names))


# --------------------------------------------------------------------------------------------
# the default system (the same components and connections as `harness pack`'s default.ssp,
# written down independently; the parameter values are read from the SSD: `default_components`)

#: Instance → (model, the parameters that define the study: modes, seeds, robot, estimator).
#: default.ssp binds these and, to every estimator, the plant's true sensor mountings and
#: 25 °C biases (49 Reals, values read from the plant at pack time; checked independently
#: in test_coupled.py). Use `default_components(ssp)` to run the system.
DEFAULT_DESIGN: dict[str, tuple[str, dict]] = {
    "trajectory": (TRAJECTORY, {"mode": "multisine", "seed": 1}),
    "plant": (PLANT, {"seed": 1, "robot": "table_one"}),
    **{e: (ESTIMATOR, {"estimator": e}) for e in ESTIMATORS},
}

#: The estimator parameters default.ssp binds to the plant's truth, per estimator instance.
TRUE_SENSOR_PARAMETERS = [
    f"acc_pose[{i}].{f}" for f in ("d", "theta", "r", "alpha") for i in JOINTS
] + [f"acc_bias[{i}].{a}" for a in "xyz" for i in JOINTS]


def default_connections() -> list[tuple[str, str, str, str]]:
    """(from instance, from variable, to instance, to variable) of the default system."""
    c = []
    for i in JOINTS:
        for base in ("q_d", "qd_d", "qdd_d"):
            c.append(("trajectory", f"{base}[{i}]", "plant", f"{base}[{i}]"))
    for e in ESTIMATORS:
        for i in JOINTS:
            c.append(("plant", f"q_meas[{i}]", e, f"q_meas[{i}]"))
            for axis in "xyz":
                c.append(("plant", f"acc[{i}].{axis}", e, f"acc[{i}].{axis}"))
    return c


NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}


def _ssd_root(ssp: Path):
    with zipfile.ZipFile(ssp) as z:
        return ElementTree.fromstring(z.read("SystemStructure.ssd"))


def ssd_parameters(ssp: Path) -> dict[str, dict[str, str]]:
    """Inline SSP parameter bindings: instance → {parameter: value as written}."""
    out = {}
    for comp in _ssd_root(ssp).iter(f"{{{NS['ssd']}}}Component"):
        params = {}
        for p in comp.iterfind(".//ssv:Parameter", NS):
            value = next(iter(p)).get("value")
            params[p.get("name")] = value
        out[comp.get("name")] = params
    return out


def _typed(kind: str, text: str):
    if kind == "Real":
        return float(text)
    if kind in ("Integer", "Enumeration"):
        return int(text)
    if kind == "Boolean":
        if text not in ("true", "false", "1", "0"):
            raise ValueError(f"not an SSP Boolean: {text!r}")
        return text in ("true", "1")
    if kind == "String":
        return text
    raise ValueError(f"unsupported ssv type {kind}")


def ssd_parameter_bindings(ssp: Path) -> dict[str, dict]:
    """Inline SSP parameter bindings typed by their ``ssv:`` element: instance →
    {parameter: float | int | bool | str}, in binding order."""
    out = {}
    for comp in _ssd_root(ssp).iter(f"{{{NS['ssd']}}}Component"):
        params = {}
        for p in comp.iterfind(".//ssv:Parameter", NS):
            value = next(iter(p))
            kind = value.tag.rsplit("}", 1)[-1]
            params[p.get("name")] = _typed(kind, value.get("value"))
        out[comp.get("name")] = params
    return out


def ssd_components(ssp: Path) -> dict[str, tuple[str, dict]]:
    """The components of an SSP as the Python master takes them: instance → (model name, typed
    parameter bindings), in declaration order. The model is the stem of the component's
    ``source`` (``resources/<model>.fmu``)."""
    bindings = ssd_parameter_bindings(ssp)
    out = {}
    for comp in _ssd_root(ssp).iter(f"{{{NS['ssd']}}}Component"):
        name = comp.get("name")
        out[name] = (Path(comp.get("source")).stem, bindings.get(name, {}))
    return out


def default_components(ssp: Path) -> dict[str, tuple[str, dict]]:
    """The default system's components with default.ssp's parameter bindings (whatever
    `harness pack` bound: the design parameters of `DEFAULT_DESIGN` and the true sensors)."""
    comps = ssd_components(ssp)
    if list(comps) != list(DEFAULT_DESIGN):
        raise AssertionError(f"{ssp}: components {list(comps)}, expected {list(DEFAULT_DESIGN)}")
    return comps


def ssd_connections(ssp: Path) -> set[tuple[str, str, str, str]]:
    """Connections of an SSP as a set of (from instance, from var, to instance, to var)."""
    return {
        (c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
        for c in _ssd_root(ssp).iter(f"{{{NS['ssd']}}}Connection")
    }


def plant_true_sensors(plant: Model, plant_parameters: dict) -> dict[str, float]:
    """The plant's true sensors read through fmpy, as the estimator parameters they become
    (``TRUE_SENSOR_PARAMETERS`` order): ``acc_pose[i].f`` = the start value of the plant's
    parameter ``acc_true[i].f``, ``acc_bias[i].a`` = its calculated parameter
    ``acc_true[i].bias_a`` after initialization with ``plant_parameters`` (the seeded 25 °C
    biases)."""
    out = {}
    for f in ("d", "theta", "r", "alpha"):
        for i in JOINTS:
            out[f"acc_pose[{i}].{f}"] = float(plant.variables[f"acc_true[{i}].{f}"].start)
    inst = plant.instantiate("true_sensors")
    try:
        inst.fmu.setupExperiment(startTime=0.0)
        for p, v in plant_parameters.items():
            inst.set(p, v)
        inst.fmu.enterInitializationMode()
        inst.fmu.exitInitializationMode()
        for a in "xyz":
            for i in JOINTS:
                (out[f"acc_bias[{i}].{a}"],) = inst.get_real([f"acc_true[{i}].bias_{a}"])
    finally:
        inst.fmu.terminate()
        inst.fmu.freeInstance()
    return out


NS_SSD = "http://ssp-standard.org/SSP1/SystemStructureDescription"
NS_SSC = "http://ssp-standard.org/SSP1/SystemStructureCommon"
NS_SSV = "http://ssp-standard.org/SSP1/SystemStructureParameterValues"


def ssp_with_output_connectors(src: Path, dst_dir: Path, outputs: dict[str, list[str]]):
    """Copies the SSP ``src`` to ``dst_dir/system/`` (unpacked) and ``dst_dir/system.ssp``,
    declaring extra Real output connectors (unconnected) so that masters which record only
    connectors (fmpy.ssp) record them too. Behaviour is unchanged: no connection is added.
    Returns (folder, zip)."""
    folder = dst_dir / "system"
    with zipfile.ZipFile(src) as z:
        z.extractall(folder)
    for prefix, uri in (("ssd", NS_SSD), ("ssc", NS_SSC), ("ssv", NS_SSV)):
        ElementTree.register_namespace(prefix, uri)
    ssd_path = folder / "SystemStructure.ssd"
    tree = ElementTree.parse(ssd_path)
    for comp in tree.getroot().iter(f"{{{NS_SSD}}}Component"):
        names = outputs.get(comp.get("name"), [])
        connectors = comp.find(f"{{{NS_SSD}}}Connectors")
        have = {c.get("name") for c in connectors}
        for n in names:
            if n in have:
                continue
            c = ElementTree.SubElement(connectors, f"{{{NS_SSD}}}Connector", name=n, kind="output")
            ElementTree.SubElement(c, f"{{{NS_SSC}}}Real")
    tree.write(ssd_path, xml_declaration=True, encoding="UTF-8")
    archive = dst_dir / "system.ssp"
    with zipfile.ZipFile(archive, "w", zipfile.ZIP_STORED) as z:
        for f in sorted(folder.rglob("*")):
            if f.is_file():
                z.write(f, f.relative_to(folder).as_posix())
    return folder, archive


# --------------------------------------------------------------------------------------------
# a Python master over FMU2Slave


class Master:
    """A fixed-step co-simulation master over fmpy's ``FMU2Slave``.

    Step order, as documented in ``harness/src/master.rs``:

    * Initialization: for each component ``setupExperiment(t0, stop)``, its parameters, then
      ``enterInitializationMode``; in topological order, inputs from the producers' current
      outputs, then read its outputs; ``exitInitializationMode`` for all; read outputs again.
    * ``gauss_seidel``: at t_k, for each component in topological order: set its inputs from
      the producers' *current* outputs, ``doStep(t_k, h)``, read its outputs. A consumer sees its
      producer's value at t_{k+1}.
    * ``jacobi``: set every input from the outputs at t_k, step everyone, read every output.
    * Time grid t_k = t0 + k·h (from k, no drift), the last point snapped to ``stop``.

    Components are given in topological order (this system has no cycles).
    """

    def __init__(
        self,
        models: dict[str, Model],
        components: dict[str, tuple[str, dict]],
        connections,
        record: dict[str, list[str]],
        order: str = "gauss_seidel",
    ):
        assert order in ("gauss_seidel", "jacobi")
        self.order = order
        self.names = list(components)
        self.instances = {
            n: models[m].instantiate(n) for n, (m, _) in components.items()
        }
        self.parameters = {n: p for n, (_, p) in components.items()}
        # per instance: output names read after every step (connected + recorded)
        outs = {n: [] for n in self.names}
        ins = {n: [] for n in self.names}  # (input name, producer, producer output)
        for a, av, b, bv in connections:
            if av not in outs[a]:
                outs[a].append(av)
            ins[b].append((bv, a, av))
        for n, vs in record.items():
            for v in vs:
                if v not in outs[n]:
                    outs[n].append(v)
        self.out_names = outs
        self.out_vrs = {n: self.instances[n].vrs(outs[n]) for n in self.names}
        self.out_vals = {n: dict.fromkeys(outs[n], 0.0) for n in self.names}
        self.in_names = {n: [x[0] for x in ins[n]] for n in self.names}
        self.in_vrs = {n: self.instances[n].vrs(self.in_names[n]) for n in self.names}
        self.in_src = {n: [(x[1], x[2]) for x in ins[n]] for n in self.names}
        self.record_spec = [(n, v) for n, vs in record.items() for v in vs]

    def _set_inputs(self, n: str) -> None:
        if self.in_vrs[n]:
            vals = [self.out_vals[p][v] for p, v in self.in_src[n]]
            self.instances[n].fmu.setReal(self.in_vrs[n], vals)

    def _get_outputs(self, n: str) -> None:
        if self.out_vrs[n]:
            vals = self.instances[n].fmu.getReal(self.out_vrs[n])
            self.out_vals[n] = dict(zip(self.out_names[n], vals))

    def _row(self) -> list[float]:
        return [self.out_vals[n][v] for n, v in self.record_spec]

    def run(self, stop: float, h: float, t0: float = 0.0):
        """Runs to ``stop``; returns (time array, {"inst.var": array})."""
        for n in self.names:
            inst = self.instances[n]
            inst.fmu.setupExperiment(startTime=t0, stopTime=stop)
            for p, v in self.parameters[n].items():
                inst.set(p, v)
            inst.fmu.enterInitializationMode()
        for n in self.names:
            self._set_inputs(n)
            self._get_outputs(n)
        for n in self.names:
            self.instances[n].fmu.exitInitializationMode()
        for n in self.names:
            self._get_outputs(n)
        times, rows = [t0], [self._row()]
        t, k = t0, 0
        while t < stop - 1e-6 * h:
            t_next = t0 + (k + 1) * h
            if t_next >= stop - 1e-6 * h:
                t_next = stop
            if self.order == "gauss_seidel":
                for n in self.names:
                    self._set_inputs(n)
                    self.instances[n].fmu.doStep(t, t_next - t)
                    self._get_outputs(n)
            else:
                for n in self.names:
                    self._set_inputs(n)
                for n in self.names:
                    self.instances[n].fmu.doStep(t, t_next - t)
                for n in self.names:
                    self._get_outputs(n)
            t, k = t_next, k + 1
            times.append(t)
            rows.append(self._row())
        data = np.array(rows)
        cols = {f"{n}.{v}": data[:, j] for j, (n, v) in enumerate(self.record_spec)}
        return np.array(times), cols

    def run_like_fmpy_ssp(self, stop: float, h: float, t0: float = 0.0):
        """The step order of ``fmpy.ssp.simulation.simulate_ssp`` (fmpy 0.3.32, read from its
        source), for comparison with it:

        * ``setupExperiment(t0)`` without a stop time, parameters, then
          ``enterInitializationMode`` and ``exitInitializationMode`` back to back: no input is
          set and no output read during initialization;
        * every connector value starts at 0.0, so the first step's inputs are 0, not the
          producers' initial outputs;
        * Jacobi steps while ``time < stop`` with ``time += h`` (accumulated, so a 1 ms grid
          to 2 s takes 2001 steps);
        * row k holds the values after the step from ``time_k`` but is labelled ``time_k``.

        Returns (labels, {"inst.var": array}) in that convention.
        """
        for n in self.names:
            inst = self.instances[n]
            inst.fmu.setupExperiment(startTime=t0)
            for p, v in self.parameters[n].items():
                inst.set(p, v)
            inst.fmu.enterInitializationMode()
            inst.fmu.exitInitializationMode()
        labels, rows = [], []
        t = t0
        while t < stop:
            # fmpy.ssp sets, steps and reads one component after the other, but its inputs
            # come from connector values updated only after every component stepped: Jacobi.
            for n in self.names:
                self._set_inputs(n)
            for n in self.names:
                self.instances[n].fmu.doStep(t, h)
                self._get_outputs(n)
            labels.append(t)
            rows.append(self._row())
            t += h
        data = np.array(rows)
        cols = {f"{n}.{v}": data[:, j] for j, (n, v) in enumerate(self.record_spec)}
        return np.array(labels), cols

    def free(self) -> None:
        for inst in self.instances.values():
            inst.fmu.terminate()
            inst.fmu.freeInstance()


# --------------------------------------------------------------------------------------------
# the harness CLI and its CSV


def read_csv(path: Path) -> dict[str, np.ndarray]:
    """A CSV with one quoted header line, as written by the harness and Reference-FMUs."""
    with open(path, newline="") as f:
        r = csv.reader(f)
        header = next(r)
        data = np.array([[float(x) for x in row] for row in r])
    return {name: data[:, j] for j, name in enumerate(header)}


def write_csv(path: Path, columns: dict[str, np.ndarray]) -> None:
    """Writes columns (``time`` first) with quoted headers and round-trip floats."""
    names = list(columns)
    n = len(columns[names[0]])
    with open(path, "w", newline="") as f:
        w = csv.writer(f, quoting=csv.QUOTE_NONNUMERIC, lineterminator="\n")
        w.writerow(names)
        for i in range(n):
            w.writerow([float(columns[c][i]) for c in names])


def harness_command() -> list[str]:
    """``cargo run --release -q -p harness --``, or the binary named by ``QDDOT_HARNESS`` (a
    development convenience when the shared work tree does not build at the moment)."""
    exe = os.environ.get("QDDOT_HARNESS")
    if exe:
        return [exe]
    return ["cargo", "run", "--release", "-q", "-p", "harness", "--"]


def run_harness(
    system: Path, out: Path, *args: str, timeout: float = 900, env: dict | None = None
) -> dict[str, np.ndarray]:
    """``cargo run --release -q -p harness -- run SYSTEM --out OUT --quiet ARGS`` → results.csv.
    ``env``: extra environment variables for the harness process."""
    cmd = [*harness_command(), "run", str(system), "--out", str(out), "--quiet", *args]
    full_env = None if env is None else {**os.environ, **env}
    p = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=timeout, env=full_env)
    if p.returncode != 0:
        raise AssertionError(
            f"{' '.join(cmd)} failed with exit code {p.returncode}:\n{p.stdout}\n{p.stderr}"
        )
    return read_csv(out / "results.csv")


def rmse(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean((np.asarray(a) - np.asarray(b)) ** 2)))
