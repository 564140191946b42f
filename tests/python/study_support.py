"""Helpers of test_study.py: the harness binary, a study file, the CLI as a subprocess, and a
real Dask cluster on 127.0.0.1 (a `dask scheduler` and `dask worker` processes started and
stopped by the test, every wait bounded)."""

from __future__ import annotations

import contextlib
import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
PACKAGE = REPO / "harness" / "python"
if str(PACKAGE) not in sys.path:
    sys.path.insert(0, str(PACKAGE))

BIN = Path(sys.executable).parent


def harness() -> str:
    h = os.environ.get("QDDOT_HARNESS") or str(REPO / "target" / "release" / "harness")
    if not Path(h).is_file():
        import pytest

        pytest.fail(f"no harness binary {h}: build it with `cargo build --release -p harness`",
                    pytrace=False)
    return h


def env() -> dict[str, str]:
    e = dict(os.environ)
    e["PYTHONPATH"] = os.pathsep.join([str(PACKAGE)] + [p for p in e.get("PYTHONPATH", "").split(os.pathsep) if p])
    e["QDDOT_HARNESS"] = harness()
    return e


def write_study(path: Path, system: Path, *, seeds=2, stop_time=2.0, grid=None,
                estimators=("ekf", "kf", "fd"), name="t", extra="") -> Path:
    text = (f'[study]\nname = "{name}"\nsystems = ["{system}"]\n'
            f"estimators = {json.dumps(list(estimators))}\nseeds = {seeds}\n"
            f"stop_time = {stop_time!r}\n{extra}\n")
    if grid:
        text += "[grid]\n" + "".join(f'"{k}" = {json.dumps(v)}\n' for k, v in grid.items())
    path.write_text(text)
    return path


def cli(*args: str, timeout: float = 240.0, check: bool = True) -> subprocess.CompletedProcess:
    p = subprocess.run([sys.executable, "-m", "qddot_study", *args], capture_output=True,
                       text=True, env=env(), timeout=timeout, cwd=REPO)
    if check and p.returncode != 0:
        raise AssertionError(f"qddot_study {' '.join(args)} exited {p.returncode}:\n{p.stderr}")
    return p


def read_csv(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def wait_for(what: str, pred, timeout: float, every: float = 0.05):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        v = pred()
        if v:
            return v
        time.sleep(every)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


def _stop(p: subprocess.Popen, grace: float = 10.0) -> None:
    if p.poll() is None:
        p.send_signal(signal.SIGTERM)
        try:
            p.wait(timeout=grace)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait(timeout=grace)


def _dask() -> list[str]:
    exe = BIN / "dask"
    return [str(exe)] if exe.is_file() else [sys.executable, "-m", "dask"]


@contextlib.contextmanager
def dask_cluster(tmp: Path, workers: int = 2, nanny: bool = False, timeout: float = 60.0):
    """A scheduler and `workers` single-threaded worker processes on 127.0.0.1; yields the
    scheduler file, the worker processes and the worker address of each process id (without a
    nanny the worker is the process itself). Workers are stopped before the scheduler."""
    sched_file = tmp / "scheduler.json"
    tmp.mkdir(parents=True, exist_ok=True)
    logs = [open(tmp / "scheduler.log", "w")]
    sched = subprocess.Popen(
        _dask() + ["scheduler", "--host", "127.0.0.1", "--port", "0", "--scheduler-file",
                   str(sched_file), "--no-dashboard"],
        stdout=logs[0], stderr=subprocess.STDOUT, env=env())
    procs: list[subprocess.Popen] = []
    try:
        def ready():
            if sched.poll() is not None:
                raise AssertionError(f"dask scheduler exited {sched.returncode}: "
                                     + (tmp / "scheduler.log").read_text()[-2000:])
            try:
                return json.loads(sched_file.read_text()).get("address")
            except (OSError, ValueError):
                return None

        wait_for("the scheduler file", ready, timeout)
        for i in range(workers):
            log = open(tmp / f"worker{i}.log", "w")
            logs.append(log)
            procs.append(subprocess.Popen(
                _dask() + ["worker", "--scheduler-file", str(sched_file), "--nthreads", "1",
                           "--nworkers", "1", "--no-dashboard", "--host", "127.0.0.1",
                           "--local-directory", str(tmp / f"worker{i}")]
                + ([] if nanny else ["--no-nanny"]),
                stdout=log, stderr=subprocess.STDOUT, env=env()))
        from distributed import Client

        with Client(scheduler_file=str(sched_file), timeout=20) as c:
            c.wait_for_workers(workers, timeout=timeout)
            address = {pid: addr for addr, pid in c.run(os.getpid).items()}
        yield sched_file, procs, address
    finally:
        for p in procs:
            _stop(p)
        _stop(sched)
        for f in logs:
            f.close()


def children(pid: int) -> list[int]:
    """The child processes of `pid` (Linux /proc)."""
    out = []
    try:
        for t in os.listdir(f"/proc/{pid}/task"):
            with open(f"/proc/{pid}/task/{t}/children") as f:
                out += [int(x) for x in f.read().split()]
    except (FileNotFoundError, ProcessLookupError):
        pass
    return out


def cmdline(pid: int) -> list[str]:
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            return [a.decode() for a in f.read().split(b"\0") if a]
    except (FileNotFoundError, ProcessLookupError):
        return []


def alive(pid: int) -> bool:
    """True while `pid` runs (a zombie counts as gone)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except (FileNotFoundError, ProcessLookupError):
        return False
