"""Running a study on Dask: planning and checking (nothing runs before the study file and its
parameters are known good), the cluster, the samples as tasks, the tables as samples finish,
resuming.

Exactly once: a sample is done when its part file exists (written atomically under its id);
a result for a sample already recorded is dropped, so a rerun task (its worker died) cannot
count twice, and a resumed study submits only the samples without a part file.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import logging
import os
import shutil
import subprocess
import sys
import tempfile
import time
import types
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterator

from . import task as task_module
from .spec import DEFAULT_SYSTEM, Study, StudyError
from .table import Output, write_atomic

PLAN_FORMAT = "qddot-study-plan/1"
PARQUET_EVERY = 10.0  # s between rewrites of results.parquet while the study runs


def repo_root() -> Path | None:
    """The repository this package sits in (harness/python/qddot_study), if it does."""
    root = Path(__file__).resolve().parents[3]
    if (root / "Cargo.toml").is_file() and (root / "harness" / "python").is_dir():
        return root
    return None


def target_dir() -> Path:
    t = os.environ.get("CARGO_TARGET_DIR")
    root = repo_root() or Path.cwd()
    if t:
        return Path(t) if Path(t).is_absolute() else root / t
    return root / "target"


def find_harness(explicit: str | None = None) -> str:
    """`--harness`, else ``$QDDOT_HARNESS``, else the repository's target/release/harness."""
    for candidate, what in ((explicit, "--harness"), (os.environ.get("QDDOT_HARNESS"), "QDDOT_HARNESS")):
        if candidate:
            p = shutil.which(candidate) or (candidate if Path(candidate).is_file() else None)
            if p is None:
                raise StudyError(f"{what}: no harness binary {candidate}")
            return str(Path(p).resolve())
    p = target_dir() / "release" / "harness"
    if p.is_file():
        return str(p)
    raise StudyError(f"no harness binary at {p}: build it with `cargo build --release -p harness` "
                     "(or name one with --harness / QDDOT_HARNESS)")


def default_ssp() -> Path:
    return target_dir() / "fmu" / "default.ssp"


def sha256_file(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


@dataclass
class SystemInfo:
    key: str
    path: Path
    sha256: str
    guids: dict[str, str]


@dataclass
class Plan:
    """A checked study: its samples (as sent to the workers) and its systems."""

    study: Study
    harness: str
    samples: list[dict[str, Any]]
    systems: dict[str, SystemInfo]
    varied: list[str]

    def to_json(self) -> dict[str, Any]:
        return {
            "format": PLAN_FORMAT,
            "study": self.study.name,
            "options": self.study.score_options(),
            "systems": {k: {"sha256": s.sha256, "guids": s.guids} for k, s in self.systems.items()},
            "samples": [{k: s[k] for k in ("index", "id", "system", "robot", "seed", "point",
                                           "varied", "params")} for s in self.samples],
        }


def _check_system(study: Study, harness: str, key: str, path: Path, robot: str | None,
                  specs: list[str]) -> dict[str, Any]:
    """`harness score --check` of one system and robot with every value of every parameter;
    problems are raised naming the study key."""
    cmd = [harness, "score", str(path), "--no-pack", "--check", "--json", "-"]
    cmd += study.score_options()
    if robot:
        cmd += ["--robot", robot]
    for s in specs:
        cmd += ["--param", s]
    where = f"study.systems ({key})"
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    except subprocess.TimeoutExpired:
        raise StudyError(f"{study.path}: {where}: checking {path} took longer than 300 s") from None
    try:
        report = json.loads(p.stdout)
    except ValueError:
        msg = p.stderr.strip().removeprefix("error: ")
        if "--estimators" in msg:
            where = "study.estimators"
        raise StudyError(f"{study.path}: {where}: {msg}") from None
    for prob in report["problems"]:
        param = prob["param"]
        if param.startswith("--robot"):
            key_ = "study.robots"
        elif param.startswith("--param "):
            name = param.removeprefix("--param ").split("=", 1)[0]
            key_ = study.origin.get(name, "study")
        elif robot and "robot" in prob["error"]:
            key_ = f"study.robots ({robot})"
        else:
            key_ = (f"study (system {key}" + (f", robot {robot}" if robot else "")
                    + ", initialized with the last value of every parameter)")
        raise StudyError(f"{study.path}: {key_}: {prob['error']}")
    return report


def _check_points(study: Study, harness: str, samples, systems: dict[str, "SystemInfo"]) -> None:
    """Every point (its first seed) through `harness score --check`, which initializes every
    instance with the point's values: a value the FMUs refuse (a stiffness ≤ 0) is found here,
    not in the middle of the study. Points without varied parameters were checked already."""
    if not study.varied_names():
        return
    firsts = {}
    for smp in samples:
        firsts.setdefault(smp.point, smp)

    def check(smp):
        cmd = [harness, "score", str(systems[smp.system].path), "--no-pack", "--check",
               "--json", "-"] + study.score_options()
        if smp.robot:
            cmd += ["--robot", smp.robot]
        for p in smp.params:
            cmd += ["--param", p]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        try:
            problems = json.loads(p.stdout)["problems"]
        except (ValueError, KeyError):
            problems = [{"error": p.stderr.strip().removeprefix("error: ")}]
        return smp, problems

    with ThreadPoolExecutor(max_workers=max(1, len(os.sched_getaffinity(0)))) as pool:
        for smp, problems in pool.map(check, firsts.values()):
            if problems:
                keys = ", ".join(sorted({study.origin.get(n, n) for n in smp.varied}))
                values = ", ".join(f"{n}={v}" for n, v in smp.varied.items())
                raise StudyError(f"{study.path}: {keys}: the point {values}"
                                 + (f" (robot {smp.robot})" if smp.robot else "")
                                 + f" is refused: {problems[0]['error']}")


def plan_study(study: Study, harness: str | None = None) -> Plan:
    """Plans and checks a study: the systems exist and load, every override of every sample
    names a parameter of the system and has its type, every robot initializes, and so does
    every point of varied parameters."""
    harness = find_harness(harness)
    samples = study.samples()
    specs: list[str] = []
    for s in samples:
        for p in s.params:
            if p not in specs:
                specs.append(p)
    systems: dict[str, SystemInfo] = {}
    for i, key in enumerate(study.systems):
        path = study.system_path(key, default_ssp())
        if not path.is_file():
            hint = (" (make it with `cargo run --release -p harness -- pack`)"
                    if key == DEFAULT_SYSTEM else "")
            raise StudyError(f"{study.path}: study.systems[{i}]: no system file {path}{hint}")
        guids = None
        for robot in study.robots:
            report = _check_system(study, harness, key, path, robot, specs)
            g = {m: f["guid"] for m, f in report["fmus"].items()}
            guids = guids or g
        systems[key] = SystemInfo(key, path.resolve(), sha256_file(path), guids or {})
    _check_points(study, harness, samples, systems)
    out = []
    for s in samples:
        sys_ = systems[s.system]
        out.append({
            "index": s.index, "id": s.id, "system": s.system, "robot": s.robot, "seed": s.seed,
            "point": s.point, "varied": s.varied, "params": list(s.params),
            "options": study.score_options(), "guids": sys_.guids,
            "system_sha256": sys_.sha256, "system_path": str(sys_.path), "harness": harness,
            "timeout": study.sample_timeout,
        })
    return Plan(study, harness, out, systems, study.varied_names())


class Progress:
    """A one-line progress bar on stderr."""

    def __init__(self, total: int, done: int, enabled: bool):
        self.total, self.done, self.enabled = total, done, enabled
        self.start = time.perf_counter()
        self.first = done
        self.tty = sys.stderr.isatty()
        self.last_print = 0.0
        self.show(force=True)

    def update(self) -> None:
        self.done += 1
        self.show(force=self.done == self.total)

    def show(self, force: bool = False) -> None:
        if not self.enabled:
            return
        now = time.perf_counter()
        if not force and not self.tty and now - self.last_print < 5.0:
            return
        self.last_print = now
        width = 30
        frac = self.done / self.total if self.total else 1.0
        bar = "#" * int(width * frac) + "." * (width - int(width * frac))
        elapsed = now - self.start
        ran = self.done - self.first
        rate = ran / elapsed if elapsed > 0 else 0.0
        eta = (self.total - self.done) / rate if rate > 0 else float("nan")
        line = (f"[{bar}] {self.done}/{self.total} samples, {elapsed:.0f} s, "
                f"{rate:.2f} samples/s, ETA {eta:.0f} s")
        if self.tty:
            sys.stderr.write("\r" + line + ("\n" if self.done == self.total else ""))
        else:
            sys.stderr.write(line + "\n")
        sys.stderr.flush()


def remote_task_module() -> types.ModuleType:
    """:mod:`.task` as a module no worker can import: Dask then pickles its functions by value
    (cloudpickle), and the scheduler and the workers need neither this package nor its
    dependencies, only ``distributed`` (plain pickle would name ``qddot_study.task``, and a
    scheduler without the package refuses the graph)."""
    mod = types.ModuleType("qddot_study_task_by_value")
    path = Path(task_module.__file__)
    exec(compile(path.read_text(encoding="utf-8"), str(path), "exec"), mod.__dict__)
    return mod


# A LocalCluster's housekeeping made cheap (its workers inherit the client's config): a sample
# is one busy core, and the statistical profiler (every 10 ms), the event-loop tick (20 ms)
# and the monitors would take a few % of the cores from the samples. A `dask worker` started
# by hand takes the same keys from its own configuration (DASK_* variables or a YAML file).
# The scheduler sends each worker thread its next sample while it runs the current one
# (worker-saturation 2): no scheduler round trip between two samples (~20 ms a sample, queued).
QUIET_WORKERS = {
    "distributed.scheduler.worker-saturation": 2.0,
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "500ms",
    "distributed.admin.system-monitor.interval": "2s",
    "distributed.worker.memory.monitor-interval": "1s",
}


def quiet_dask() -> None:
    """Dask's own logging down to warnings (it logs every connection at INFO)."""
    for name in ("distributed", "dask"):
        logging.getLogger(name).setLevel(logging.WARNING)


@contextlib.contextmanager
def connect(scheduler: str | None = None, scheduler_file: str | None = None,
            workers: int | None = None, timeout: float = 30.0) -> Iterator[Any]:
    """A Dask client: to `scheduler` (tcp://host:8786) or `scheduler_file`, else on a new
    LocalCluster of `workers` single-threaded worker processes (default: one per core)."""
    import dask
    from distributed import Client, LocalCluster

    quiet_dask()

    if scheduler or scheduler_file:
        kw = {"scheduler_file": scheduler_file} if scheduler_file else {"address": scheduler}
        try:
            client = Client(timeout=timeout, **kw)
        except OSError as e:
            raise StudyError(f"cannot reach the Dask scheduler {scheduler or scheduler_file}: {e}") from None
        try:
            yield client
        finally:
            client.close()
        return
    n = workers or len(os.sched_getaffinity(0))
    dask.config.set(QUIET_WORKERS)
    # The workers' own logs silenced (their shutdown races print tracebacks); a sample's
    # failure reaches the study through its future, with the harness's message.
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                           dashboard_address=None, silence_logs=logging.CRITICAL)
    client = Client(cluster)
    try:
        yield client
    finally:
        # Shutting a LocalCluster down races heartbeats against closing comms, which Dask
        # logs as errors with tracebacks: nothing of the study's, so not shown.
        logging.getLogger("distributed").setLevel(logging.CRITICAL)
        client.close()
        cluster.close()
        quiet_dask()


@dataclass
class RunResult:
    out: Path
    planned: int
    already_done: int
    ran: int
    dropped_duplicates: int
    wall_seconds: float
    complete: bool
    parts: dict[str, dict] = field(default_factory=dict)


def prepare_output(plan: Plan, out: Path) -> Output:
    """Refuses an output folder holding another study; writes plan.json otherwise."""
    new = plan.to_json()
    plan_file = out / "plan.json"
    if plan_file.exists():
        try:
            old = json.loads(plan_file.read_text())
        except ValueError:
            raise StudyError(f"{plan_file}: not a study plan (delete the folder or use another --out)") from None
        if old != new:
            what = [k for k in ("format", "study", "options", "systems", "samples")
                    if old.get(k) != new.get(k)]
            raise StudyError(
                f"{out} holds another study (its plan.json differs in {', '.join(what)}): "
                "delete it or use another --out"
            )
    out.mkdir(parents=True, exist_ok=True)
    write_atomic(plan_file, json.dumps(new, indent=1, sort_keys=True))
    return Output(out, plan.varied)


def run_plan(plan: Plan, client: Any, out: Path, *, progress: bool = True,
             shared_system: bool = False, timeout: float | None = None,
             summary: bool = True) -> RunResult:
    """Runs the samples of `plan` not yet in `out` on `client` (see the module docs)."""
    from distributed import as_completed

    remote = remote_task_module()
    output = prepare_output(plan, out)
    planned = {s["id"]: s for s in plan.samples}
    parts = output.done(planned)
    already = len(parts)
    output.rewrite_csv(plan.samples, parts)
    todo = [s for s in plan.samples if s["id"] not in parts]
    started = time.perf_counter()
    bar = Progress(len(plan.samples), already, progress)
    data = {}
    if not shared_system:
        # Every worker gets each system file once (a worker that joins later fetches it from
        # a peer); the samples then go to whichever worker is free.
        for key, info in plan.systems.items():
            data[key] = client.scatter(info.path.read_bytes(), broadcast=True, hash=False)
    futures = {}
    for s in todo:
        f = client.submit(remote.run_sample, s, data.get(s["system"]),
                          key=f"qddot-sample-{s['id']}", pure=False, retries=2)
        futures[f.key] = (f, s)
    ran = dropped = 0
    last_parquet = time.perf_counter()
    try:
        for f in as_completed([f for f, _ in futures.values()], timeout=timeout):
            _, s = futures[f.key]
            if f.status != "finished":
                exc = f.exception()
                raise StudyError(f"sample {s['index']} ({s['id']}: {', '.join(s['params'])}) "
                                 f"failed: {exc}")
            part = f.result()
            f.release()
            part = {**part, "index": s["index"]}
            if output.save_part(part):
                parts[s["id"]] = part
                output.append_csv(s, part)
                ran += 1
                bar.update()
            else:
                dropped += 1
            if time.perf_counter() - last_parquet > PARQUET_EVERY:
                output.write_parquet(plan.samples, parts)
                last_parquet = time.perf_counter()
    except BaseException as e:
        for f, _ in futures.values():
            f.cancel()
        if isinstance(e, TimeoutError):
            raise StudyError(f"the study did not finish within --timeout {timeout} s "
                             f"({len(parts)} of {len(plan.samples)} samples done; the same "
                             "command resumes it)") from None
        raise
    finally:
        wall = time.perf_counter() - started
        output.rewrite_csv(plan.samples, parts)
        output.write_parquet(plan.samples, parts)
        output.write_samples(plan.samples, parts)
    complete = len(parts) == len(plan.samples)
    if complete and summary:
        from .summary import write_summary

        write_summary(out, plan.study, plan.samples, parts)
    return RunResult(out, len(plan.samples), already, ran, dropped, wall, complete, parts)
