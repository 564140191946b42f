"""``python -m qddot_study bench``: samples per second with 1 and with 2 workers in one run
(parallel efficiency = rate₂ / (2 · rate₁)) and the Dask path's per-sample overhead against
running the same `harness score` commands by hand, one after the other.

Each stage runs the same N samples (seeds 1..N of the default system, every estimator) after
one warm-up sample on the same cluster (worker start-up and the first copy of the system are
not counted). A sample is one core's work (`score` runs on one thread), so two workers on two
cores can at best double the rate.
"""

from __future__ import annotations

import statistics
import subprocess
import tempfile
import time
from pathlib import Path

from .runner import connect, plan_study, run_plan
from .spec import load_study
from .task import score_command


def _study(dir_: Path, name: str, seeds: int, first: int, stop_time: float):
    p = dir_ / f"{name}.toml"
    p.write_text(f'[study]\nname = "{name}"\nseeds = {seeds}\nfirst_seed = {first}\n'
                 f"stop_time = {stop_time!r}\n")
    return load_study(p)


def bench(samples: int = 16, stop_time: float = 20.0, harness: str | None = None,
          repeats: int = 1) -> dict:
    with tempfile.TemporaryDirectory(prefix="qddot-bench-") as tmp:
        tmp = Path(tmp)
        plan = plan_study(_study(tmp, "bench", samples, 1, stop_time), harness)
        warm = plan_study(_study(tmp, "warmup", 1, 10_000, stop_time), harness)
        # By hand: the workers' commands, one after the other.
        by_hand = []
        for s in plan.samples:
            out = tmp / "hand.json"
            cmd = score_command(plan.harness, Path(s["system_path"]), s, out)
            t = time.perf_counter()
            subprocess.run(cmd, check=True, capture_output=True)
            by_hand.append(time.perf_counter() - t)
        hand = statistics.mean(by_hand)
        print(f"by hand: {samples} samples of {stop_time} s, {hand:.3f} s each "
              f"(min {min(by_hand):.3f}, max {max(by_hand):.3f}), {1 / hand:.3f} samples/s")
        rates: dict[int, list[float]] = {1: [], 2: []}
        walls: dict[int, list[float]] = {1: [], 2: []}
        worker_overhead = []
        for rep in range(repeats):
            for n in (1, 2):
                with connect(workers=n) as client:
                    run_plan(warm, client, tmp / f"warm{n}_{rep}", progress=False, summary=False)
                    r = run_plan(plan, client, tmp / f"dask{n}_{rep}", progress=False,
                                 summary=False)
                assert r.complete and r.ran == samples
                rates[n].append(samples / r.wall_seconds)
                walls[n].append(r.wall_seconds)
                worker_overhead += [p["task_seconds"] - p["process_seconds"]
                                    for p in r.parts.values()]
                print(f"{n} worker{'s' if n > 1 else ''}: {samples} samples in "
                      f"{r.wall_seconds:.3f} s, {rates[n][-1]:.3f} samples/s")
        r1, r2 = max(rates[1]), max(rates[2])
        eff = r2 / (2 * r1)
        per_sample = min(walls[1]) / samples
        overhead = (per_sample - hand) / hand
        inside = statistics.mean(worker_overhead)
        print(f"parallel efficiency (2 workers vs 1): {eff:.3f}  (target >= 0.85)")
        print(f"Dask path overhead per sample (1 worker, wall/N {per_sample:.3f} s vs by hand "
              f"{hand:.3f} s): {100 * overhead:+.2f} %  (target <= 5 %); inside the task "
              f"(around the score process) {1e3 * inside:.1f} ms")
        return {"by_hand_seconds": hand, "rate_1": r1, "rate_2": r2, "efficiency": eff,
                "overhead": overhead, "task_overhead_seconds": inside}
