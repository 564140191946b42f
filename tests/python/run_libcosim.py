"""Runs an SSP system under libcosim (libcosimpy) and writes a CSV in the harness's format.

Meant to run in a SUBPROCESS: libcosim segfaults, instead of raising, on a broken FMU (a GUID
mismatch, a missing export), so the caller checks the exit code.

    python run_libcosim.py SSP_DIR STOP_TIME STEP OUT.csv INSTANCE.VARIABLE...

SSP_DIR is an unpacked SSP (a folder with SystemStructure.ssd and resources/). The CSV's first
column is "time", then one column per requested Real variable, recorded after every
communication step (and at t0, after initialization), headers quoted as "instance.variable".
libcosim's fixed-step algorithm is Jacobi: a consumer's inputs are the producer's outputs of
the previous communication point.
"""

from __future__ import annotations

import csv
import sys
import zipfile
from pathlib import Path
from xml.etree import ElementTree

from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver

def value_references(fmu: Path) -> dict[str, int]:
    with zipfile.ZipFile(fmu) as z:
        root = ElementTree.fromstring(z.read("modelDescription.xml"))
    return {v.get("name"): int(v.get("valueReference")) for v in root.iter("ScalarVariable")}


def component_sources(ssp_dir: Path) -> dict[str, Path]:
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}
    root = ElementTree.parse(ssp_dir / "SystemStructure.ssd").getroot()
    return {
        c.get("name"): ssp_dir / c.get("source")
        for c in root.iter(f"{{{ns['ssd']}}}Component")
    }


def main(argv: list[str]) -> int:
    ssp_dir = Path(argv[1])
    stop = float(argv[2])
    step = float(argv[3])
    out = Path(argv[4])
    wanted = argv[5:]
    step_ns = round(step * 1e9)
    n_steps = round(stop / step)

    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_ssp_file(str(ssp_dir), step_size=step_ns)
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)

    sources = component_sources(ssp_dir)
    vr_cache: dict[Path, dict[str, int]] = {}
    columns = []  # (slave index, vr)
    for full in wanted:
        inst, var = full.split(".", 1)
        src = sources[inst]
        if src not in vr_cache:
            vr_cache[src] = value_references(src)
        index = execution.slave_index_from_instance_name(inst)
        if index is None:
            print(f"no slave named {inst!r}", file=sys.stderr)
            return 2
        columns.append((index, vr_cache[src][var]))
    by_slave: dict[int, list[int]] = {}
    for index, vr in columns:
        by_slave.setdefault(index, []).append(vr)

    def row() -> list[float]:
        values = {i: dict(zip(vrs, observer.last_real_values(i, vrs))) for i, vrs in by_slave.items()}
        return [values[i][vr] for i, vr in columns]

    rows = []
    # The first step() initializes the execution (setup, initial values, transfers) and then
    # steps once; the observer's values before it would be undefined, so t0 is not recorded.
    for k in range(1, n_steps + 1):
        if not execution.step():
            print(f"libcosim step {k} failed", file=sys.stderr)
            return 3
        rows.append([k * step_ns / 1e9, *row()])
    with open(out, "w", newline="") as f:
        w = csv.writer(f, quoting=csv.QUOTE_NONNUMERIC, lineterminator="\n")
        w.writerow(["time", *wanted])
        w.writerows(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
