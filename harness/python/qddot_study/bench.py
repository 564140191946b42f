"""``python -m qddot_study bench``: samples per second with 1 and with 2 workers in one run
(parallel efficiency = rate₂ / (2 · rate₁)) and the Dask path's per-sample overhead: the
1-worker run's wall time per sample against its own samples' `harness score` process times
(measured in the same run, so under the same load), and against running the same commands by
hand, one after the other.

Each stage runs the same N samples (seeds 1..N of the default system, every estimator) after
one warm-up sample on the same cluster (worker start-up and the first copy of the system are
not counted); the stages alternate for a few rounds and each keeps its best round. A sample is one core's work (`score` runs on one thread), so two workers on two
cores can at best double the rate.
"""

from __future__ import annotations

import os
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


def bench(samples: int = 8, stop_time: float = 20.0, harness: str | None = None,
          repeats: int = 3) -> dict:
    """Runs the three stages `repeats` times, alternating (by hand, 1 worker, 2 workers), and
    takes each stage's best: on a shared machine a stage is only ever slowed down."""
    with tempfile.TemporaryDirectory(prefix="qddot-bench-") as tmp:
        tmp = Path(tmp)
        plan = plan_study(_study(tmp, "bench", samples, 1, stop_time), harness)
        warm = plan_study(_study(tmp, "warmup", 1, 10_000, stop_time), harness)
        hand_walls: list[float] = []
        walls: dict[int, list[float]] = {1: [], 2: []}
        inside: list[float] = []
        own: list[float] = []
        own_per_round: list[tuple[float, float]] = []
        busy: dict[int, list[float]] = {1: [], 2: []}
        cpu_per_sample: dict[int, list[float]] = {1: [], 2: []}
        load_before = os.getloadavg()
        print(f"{samples} samples of {stop_time} s (default system, every estimator), "
              f"{repeats} rounds")
        for rep in range(repeats):
            # By hand: the workers' commands, one after the other.
            t0 = time.perf_counter()
            for s in plan.samples:
                cmd = score_command(plan.harness, Path(s["system_path"]), s, tmp / "hand.json")
                subprocess.run(cmd, check=True, capture_output=True)
            hand_walls.append(time.perf_counter() - t0)
            line = [f"round {rep + 1}: by hand {hand_walls[-1]:.3f} s"]
            for n in (1, 2):
                with connect(workers=n) as client:
                    run_plan(warm, client, tmp / f"warm{n}_{rep}", progress=False, summary=False)
                    r = run_plan(plan, client, tmp / f"dask{n}_{rep}", progress=False,
                                 summary=False)
                if not (r.complete and r.ran == samples):
                    raise RuntimeError(f"{n} workers: {r.ran} of {samples} samples ran")
                walls[n].append(r.wall_seconds)
                cpu = sum(p.get("process_cpu_seconds", 0.0) for p in r.parts.values())
                busy[n].append(cpu / (n * r.wall_seconds))
                cpu_per_sample[n].append(cpu / samples)
                if n == 1:
                    # The same run's own sample times: wall/N minus them is what the Dask path
                    # adds per sample, measured under the same load.
                    proc = [p["process_seconds"] for p in r.parts.values()]
                    own_per_round.append((r.wall_seconds / samples, statistics.mean(proc)))
                inside += [p["task_seconds"] - p["process_seconds"] for p in r.parts.values()]
                own += [p["report"]["wall_seconds"]["total"] for p in r.parts.values()]
                line.append(f"{n} worker{'s' if n > 1 else ''} {r.wall_seconds:.3f} s")
            print(", ".join(line))
        hand = min(hand_walls) / samples
        r1 = samples / min(walls[1])
        r2 = samples / min(walls[2])
        eff = r2 / (2 * r1)
        per_sample = min(walls[1]) / samples
        vs_hand = (per_sample - hand) / hand
        # Per round (1 worker): wall/N against the mean of the same run's score processes.
        rel = [(w - p) / p for w, p in own_per_round]
        overhead = statistics.median(rel)
        in_task = statistics.mean(inside)
        score_own = statistics.median(own)
        print(f"by hand: {hand:.3f} s per sample ({1 / hand:.3f} samples/s); harness score's own "
              f"wall time (its JSON) median {score_own:.3f} s")
        print(f"1 worker: {r1:.3f} samples/s; 2 workers: {r2:.3f} samples/s")
        print(f"parallel efficiency (2 workers vs 1): {eff:.3f}  (target >= 0.85)")
        print("  the score processes' CPU time per sample: "
              f"{statistics.median(cpu_per_sample[1]):.3f} s with 1 worker, "
              f"{statistics.median(cpu_per_sample[2]):.3f} s with 2; the share of a core each "
              f"worker's samples got: {statistics.median(busy[1]):.2f} with 1, "
              f"{statistics.median(busy[2]):.2f} with 2 (below 1: the machine's other load); "
              f"load average {load_before[0]:.2f} before, {os.getloadavg()[0]:.2f} after")
        print("Dask path overhead per sample, 1 worker, wall/N against the same run's score "
              "processes: " + ", ".join(f"{1e3 * (w - p):+.1f} ms ({100 * x:+.2f} %)"
                                        for (w, p), x in zip(own_per_round, rel))
              + f"; median {100 * overhead:+.2f} %  (target <= 5 %)")
        print(f"  against by hand (best rounds, {per_sample:.3f} s vs {hand:.3f} s): "
              f"{100 * vs_hand:+.2f} %; inside the task, around the score process, "
              f"{1e3 * in_task:.1f} ms")
        return {"by_hand_seconds": hand, "core_share": {n: statistics.median(v) for n, v in busy.items()}, "rate_1": r1, "rate_2": r2, "efficiency": eff,
                "overhead": overhead, "overhead_vs_by_hand": vs_hand,
                "task_overhead_seconds": in_task,
                "score_seconds": score_own}
