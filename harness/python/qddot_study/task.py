"""What runs on a Dask worker: one sample = one `harness score` process.

This module uses the standard library only and is sent to the workers by value
(cloudpickle), so a worker needs Python, ``distributed`` and the harness binary, not this
package.

**The FMUs travel with the task.** The system file (an .ssp with its FMUs inside) is
scattered to every worker once (a worker that joins later fetches it from a peer) and is an
argument of every sample's task; a worker writes it once into its local directory, named by
its SHA-256, and every sample it runs reads that copy. With ``shared=True`` (``--shared-system``) the task carries the path instead and
every worker must see the file there. Either way the worker checks the file's SHA-256 and, in
the score's report, the GUIDs of the FMUs it ran against those the client planned with: a
worker with other FMUs is refused (:class:`ForeignFmus`).

**The harness binary** is ``$QDDOT_HARNESS`` in the worker's environment when set, else the
path the client sent (the client's ``target/release/harness``), so a worker on another
machine points ``QDDOT_HARNESS`` at its own build.
"""

from __future__ import annotations

import hashlib
import json
import os
import resource
import subprocess
import tempfile
import time
from pathlib import Path
from typing import Any


class ForeignFmus(RuntimeError):
    """The worker ran other FMUs (or another system file) than the study planned with."""


class SampleFailed(RuntimeError):
    """`harness score` failed on a sample."""


def _worker_dir() -> Path:
    try:
        from distributed import get_worker

        return Path(get_worker().local_directory)
    except (ImportError, ValueError):
        return Path(tempfile.gettempdir())


def _worker_name() -> str:
    try:
        from distributed import get_worker

        return get_worker().address
    except (ImportError, ValueError):
        return f"local-{os.getpid()}"


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def sha256_file(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def materialize(data: bytes, sha256: str) -> Path:
    """The system file in this worker's directory (written once, atomically)."""
    d = _worker_dir() / "qddot-systems"
    d.mkdir(parents=True, exist_ok=True)
    path = d / f"{sha256}.ssp"
    if not path.exists():
        got = hashlib.sha256(data).hexdigest()
        if got != sha256:
            raise ForeignFmus(f"{_worker_name()}: the system received has SHA-256 {got}, "
                              f"the study planned {sha256}")
        fd, tmp = tempfile.mkstemp(dir=d, suffix=".part")
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    return path


def score_command(harness: str, system: Path, sample: dict[str, Any], json_out: Path) -> list[str]:
    """The `harness score` command of a sample (the same one a user runs by hand)."""
    cmd = [harness, "score", str(system), "--no-pack", "--quiet", "--json", str(json_out)]
    cmd += sample["options"]
    if sample.get("robot"):
        cmd += ["--robot", sample["robot"]]
    for p in sample["params"]:
        cmd += ["--param", p]
    return cmd


def check_report(report: dict[str, Any], sample: dict[str, Any]) -> None:
    """Refuses a report whose FMUs' GUIDs differ from the planned ones."""
    got = {m: f["guid"] for m, f in report.get("fmus", {}).items()}
    want = sample["guids"]
    if got != want:
        diff = ", ".join(
            f"{m}: {got.get(m)} instead of {want.get(m)}"
            for m in sorted(set(got) | set(want)) if got.get(m) != want.get(m)
        )
        raise ForeignFmus(f"{_worker_name()} ran other FMUs than the study planned ({diff})")


def run_sample(sample: dict[str, Any], data: bytes | None) -> dict[str, Any]:
    """Runs one sample on this worker; returns the score report plus where and how long."""
    started = time.perf_counter()
    if data is None:
        system = Path(sample["system_path"])
        if not system.is_file():
            raise ForeignFmus(f"{_worker_name()}: no system file {system} on this worker")
        got = sha256_file(system)
        if got != sample["system_sha256"]:
            raise ForeignFmus(f"{_worker_name()}: {system} has SHA-256 {got}, the study planned "
                              f"{sample['system_sha256']} (another system on this worker)")
    else:
        system = materialize(data, sample["system_sha256"])
    harness = os.environ.get("QDDOT_HARNESS") or sample["harness"]
    with tempfile.TemporaryDirectory(prefix="qddot-sample-", dir=_worker_dir()) as tmp:
        out = Path(tmp) / "score.json"
        cmd = score_command(harness, system, sample, out) + ["--exit-with-parent"]
        run_started = time.perf_counter()
        cpu_before = _children_cpu()
        try:
            p = subprocess.run(cmd, capture_output=True, text=True, timeout=sample["timeout"],
                               cwd=tmp)
        except FileNotFoundError:
            raise SampleFailed(f"{_worker_name()}: no harness binary {harness} (set QDDOT_HARNESS "
                               "on the worker)") from None
        except subprocess.TimeoutExpired:
            raise SampleFailed(f"sample {sample['id']}: harness score ran longer than "
                               f"{sample['timeout']} s") from None
        run_seconds = time.perf_counter() - run_started
        cpu_seconds = _children_cpu() - cpu_before
        if p.returncode != 0:
            raise SampleFailed(f"sample {sample['id']} on {_worker_name()}: harness score exited "
                               f"{p.returncode}: {p.stderr.strip()[-2000:]}")
        report = json.loads(out.read_text())
    check_report(report, sample)
    return {
        "id": sample["id"],
        "report": report,
        "worker": _worker_name(),
        "process_seconds": run_seconds,
        # CPU time of the score process (children's usage of this worker process: it runs one
        # sample at a time).
        "process_cpu_seconds": cpu_seconds,
        "task_seconds": time.perf_counter() - started,
    }
