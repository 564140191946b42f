"""A foreign FMU: ``foreign/DoubleIntegrator.py`` built offline with pythonfmu (pinned in
requirements.txt) into a Co-Simulation FMU, coupled to our JointTrajectory in a tiny SSP
(``trajectory.qdd_d[2] → integrator.a``, parameter ``integrator.gain = 2`` bound in the SSD),
run by the Rust harness (``harness run``, Gauss–Seidel) and by fmpy (the Python master over
FMU2Slave, and fmpy.simulate_fmu on the integrator alone fed from a CSV), and compared.

The integrator is exact for a zero-order-hold input, so its outputs are also checked against
the closed form v_k = gain·h·Σ_{j≤k} a_j, x_k = Σ (v_{j−1}·h + gain·a_j·h²/2), where a_j is the
input it received in step j − 1 → j (under Gauss–Seidel: the trajectory's qdd_d(t_j)).

pythonfmu's binary does not link libpython: it expects the host process to provide Python
(``needsExecutionTool="true"``). fmpy runs inside Python; the harness, a Rust program, gets
the interpreter's shared library through LD_PRELOAD.
"""

from __future__ import annotations

import subprocess
import sysconfig
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy.util import read_csv as fmpy_read_csv
from fmpy.validation import validate_fmu

import qddot_fmpy as q

H = 1e-3
STOP = 1.0
GAIN = 2.0
FOREIGN = Path(__file__).parent / "foreign" / "DoubleIntegrator.py"

SSD = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="foreign">
  <ssd:System name="root">
    <ssd:Elements>
      <ssd:Component name="trajectory" type="application/x-fmu-sharedlibrary" source="resources/JointTrajectory.fmu">
        <ssd:Connectors>
          <ssd:Connector name="qdd_d[2]" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
      <ssd:Component name="integrator" type="application/x-fmu-sharedlibrary" source="resources/DoubleIntegrator.fmu">
        <ssd:Connectors>
          <ssd:Connector name="a" kind="input"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="v" kind="output"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="x" kind="output"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="gain" kind="parameter"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
        <ssd:ParameterBindings>
          <ssd:ParameterBinding>
            <ssd:ParameterValues>
              <ssv:ParameterSet version="1.0" name="integrator">
                <ssv:Parameters>
                  <ssv:Parameter name="gain"><ssv:Real value="{gain}"/></ssv:Parameter>
                </ssv:Parameters>
              </ssv:ParameterSet>
            </ssd:ParameterValues>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="trajectory" startConnector="qdd_d[2]" endElement="integrator" endConnector="a"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="{stop}"/>
</ssd:SystemStructureDescription>
"""


@pytest.fixture(scope="module")
def foreign_fmu(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("pythonfmu")
    p = subprocess.run(
        [str(q.VENV_BIN / "pythonfmu"), "build", "-f", str(FOREIGN), "-d", str(out)],
        capture_output=True, text=True, timeout=300, cwd=out,
    )
    fmu = out / "DoubleIntegrator.fmu"
    assert p.returncode == 0 and fmu.is_file(), f"pythonfmu build failed:\n{p.stdout}\n{p.stderr}"
    return fmu


@pytest.fixture(scope="module")
def tiny_ssp(packed, foreign_fmu, tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("tiny") / "system"
    (folder / "resources").mkdir(parents=True)
    (folder / "resources" / "JointTrajectory.fmu").write_bytes(packed[q.TRAJECTORY].read_bytes())
    (folder / "resources" / "DoubleIntegrator.fmu").write_bytes(foreign_fmu.read_bytes())
    (folder / "SystemStructure.ssd").write_text(SSD.format(gain=GAIN, stop=STOP))
    return folder


def libpython() -> Path:
    if not sysconfig.get_config_var("Py_ENABLE_SHARED"):
        pytest.skip("this Python has no shared libpython to preload into the harness")
    return Path(sysconfig.get_config_var("LIBDIR")) / sysconfig.get_config_var("INSTSONAME")


@pytest.fixture(scope="module")
def harness_run(tiny_ssp, tmp_path_factory):
    return q.run_harness(
        tiny_ssp, tmp_path_factory.mktemp("foreign_out"), "--stop-time", str(STOP),
        env={"LD_PRELOAD": str(libpython())},
    )


def test_pythonfmu_fmu_is_what_fmpy_reports(foreign_fmu):
    """The foreign FMU carries a real-world defect that a lenient master must tolerate:
    pythonfmu leaves ModelStructure/InitialUnknowns empty."""
    problems = validate_fmu(str(foreign_fmu))
    assert any("InitialUnknowns" in p for p in problems), problems


def closed_form(a_received: np.ndarray, gain: float):
    """v, x after each step from the inputs a_received[j] used in step j (exact ZOH)."""
    v = np.zeros(len(a_received) + 1)
    x = np.zeros(len(a_received) + 1)
    for j, a in enumerate(a_received):
        x[j + 1] = x[j] + v[j] * H + 0.5 * gain * a * H * H
        v[j + 1] = v[j] + gain * a * H
    return v, x


def test_harness_runs_the_foreign_fmu_to_the_closed_form(harness_run):
    r = harness_run
    assert len(r["time"]) == round(STOP / H) + 1
    a = r["trajectory.qdd_d[2]"]
    # Gauss–Seidel: the integrator's step k → k+1 receives the trajectory's NEW qdd_d(t_{k+1})
    v, x = closed_form(a[1:], GAIN)
    np.testing.assert_allclose(r["integrator.v"], v, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(r["integrator.x"], x, rtol=1e-12, atol=1e-15)
    # and v tracks gain·qd_d (qd_d(0) = 0) up to the right-rectangle rule's error,
    # gain·(h/2·|a(t) − a(0)| + O(h²)) ≤ gain·h·max|a|
    qd = r["trajectory.qd_d[2]"]
    assert qd[0] == 0.0
    err = np.max(np.abs(r["integrator.v"] - GAIN * qd))
    assert err <= GAIN * H * np.max(np.abs(a)), err


def test_fmpy_master_equals_the_harness(models, foreign_fmu, harness_run):
    integrator = q.Model.load(foreign_fmu)
    try:
        master = q.Master(
            {q.TRAJECTORY: models[q.TRAJECTORY], "DoubleIntegrator": integrator},
            {
                "trajectory": (q.TRAJECTORY, {}),
                "integrator": ("DoubleIntegrator", {"gain": GAIN}),
            },
            [("trajectory", "qdd_d[2]", "integrator", "a")],
            {"trajectory": ["qdd_d[2]"], "integrator": ["v", "x"]},
        )
        try:
            t, cols = master.run(STOP, H)
        finally:
            master.free()
    finally:
        integrator.cleanup()
    np.testing.assert_array_equal(t, harness_run["time"])
    for name in ("trajectory.qdd_d[2]", "integrator.v", "integrator.x"):
        np.testing.assert_array_equal(cols[name], harness_run[name], err_msg=name)


def test_fmpy_simulate_fmu_with_csv_input_equals_the_harness(foreign_fmu, harness_run, tmp_path):
    """The integrator alone under fmpy.simulate_fmu, its input from a CSV holding, at t_k, the
    value the harness gave it in step k (the trajectory's qdd_d(t_{k+1}))."""
    r = harness_run
    a = r["trajectory.qdd_d[2]"]
    t = r["time"]
    csv_path = tmp_path / "DoubleIntegrator_in.csv"
    q.write_csv(csv_path, {"time": t[:-1], "a": a[1:]})
    inp = fmpy_read_csv(str(csv_path))
    # validate=False: fmpy's validation rejects pythonfmu's empty InitialUnknowns (see above)
    res = fmpy.simulate_fmu(
        str(foreign_fmu), validate=False, fmi_type="CoSimulation", stop_time=STOP - H,
        output_interval=H, input=inp, start_values={"gain": GAIN}, output=["v", "x"],
    )
    n = len(res)
    assert n == len(t) - 1
    np.testing.assert_allclose(res["v"], r["integrator.v"][:n], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(res["x"], r["integrator.x"][:n], rtol=1e-12, atol=1e-15)
