"""``python -m qddot_study``: run, check and summarize studies; the Dask path's benchmark.

::

    python -m qddot_study run STUDY.toml [--scheduler tcp://host:8786 | --scheduler-file S.json]
                              [--workers N] [--out DIR] [--harness PATH] [--shared-system]
                              [--no-progress] [--timeout S]
    python -m qddot_study check STUDY.toml [--harness PATH]
    python -m qddot_study summary OUT_DIR STUDY.toml
    python -m qddot_study bench [--samples N] [--stop-time T] [--harness PATH]

The entry point is guarded (``if __name__ == "__main__"``): the LocalCluster starts worker
processes that import this module again.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def _run(args: argparse.Namespace) -> int:
    from .runner import connect, plan_study, run_plan
    from .spec import load_study

    study = load_study(args.study)
    plan = plan_study(study, args.harness)
    out = Path(args.out) if args.out else Path("out") / "studies" / study.name
    where = (args.scheduler or args.scheduler_file or
             f"a LocalCluster of {args.workers or 'one worker per core'}")
    print(f"study {study.name}: {len(plan.samples)} samples on {where} -> {out}", file=sys.stderr)
    with connect(args.scheduler, args.scheduler_file, args.workers) as client:
        nworkers = len(client.scheduler_info(n_workers=-1)["workers"])
        r = run_plan(plan, client, out, progress=not args.no_progress,
                     shared_system=args.shared_system, timeout=args.timeout)
    print(f"{r.ran} samples run ({r.already_done} already done, {r.dropped_duplicates} duplicate "
          f"results dropped) on {nworkers} workers in {r.wall_seconds:.2f} s wall"
          + (f", {r.ran / r.wall_seconds:.2f} samples/s" if r.ran and r.wall_seconds > 0 else ""))
    for f in ("results.csv", "results.parquet", "samples.csv", "summary.md", "summary.json"):
        if (out / f).exists():
            print(f"wrote {out / f}")
    return 0 if r.complete else 1


def _check(args: argparse.Namespace) -> int:
    from .runner import plan_study
    from .spec import load_study

    study = load_study(args.study)
    plan = plan_study(study, args.harness)
    points = len({s["point"] for s in plan.samples})
    print(f"{args.study}: OK, {len(plan.samples)} samples ({points} points × "
          f"{len(study.seeds)} seeds)")
    for k, s in plan.systems.items():
        print(f"  system {k}: {s.path} sha256 {s.sha256[:16]}…, GUIDs {s.guids}")
    return 0


def _summary(args: argparse.Namespace) -> int:
    from .runner import plan_study
    from .spec import load_study
    from .summary import write_summary
    from .table import Output

    study = load_study(args.study)
    plan = plan_study(study, args.harness)
    out = Path(args.out_dir)
    parts = Output(out, plan.varied).done({s["id"]: s for s in plan.samples})
    write_summary(out, study, plan.samples, parts)
    print(f"wrote {out / 'summary.md'} ({len(parts)} of {len(plan.samples)} samples)")
    return 0


def _bench(args: argparse.Namespace) -> int:
    from .bench import bench

    bench(samples=args.samples, stop_time=args.stop_time, harness=args.harness,
          repeats=args.repeats)
    return 0


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m qddot_study", description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run a study (resumes what an earlier run left)")
    r.add_argument("study")
    r.add_argument("--scheduler", help="a running Dask scheduler, tcp://host:8786")
    r.add_argument("--scheduler-file", help="a running Dask scheduler's scheduler file")
    r.add_argument("--workers", type=int, help="LocalCluster worker processes (default: cores)")
    r.add_argument("--out", help="output folder (default out/studies/<name>)")
    r.add_argument("--harness", help="the harness binary (default $QDDOT_HARNESS, else "
                                     "target/release/harness)")
    r.add_argument("--shared-system", action="store_true",
                   help="workers read the system file at its path instead of receiving it")
    r.add_argument("--no-progress", action="store_true")
    r.add_argument("--timeout", type=float, help="give up when the study has not finished after this long (s)")
    r.set_defaults(func=_run)
    c = sub.add_parser("check", help="check a study file and its parameters, run nothing")
    c.add_argument("study")
    c.add_argument("--harness")
    c.set_defaults(func=_check)
    s = sub.add_parser("summary", help="rewrite a study's summary from its finished samples")
    s.add_argument("out_dir")
    s.add_argument("study")
    s.add_argument("--harness")
    s.set_defaults(func=_summary)
    b = sub.add_parser("bench", help="samples/s with 1 and 2 workers, the Dask path's overhead")
    b.add_argument("--samples", type=int, default=8)
    b.add_argument("--stop-time", type=float, default=20.0)
    b.add_argument("--repeats", type=int, default=3)
    b.add_argument("--harness")
    b.set_defaults(func=_bench)
    args = p.parse_args(argv)
    from .spec import StudyError

    try:
        return args.func(args)
    except StudyError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted: the finished samples are kept; run the same command to resume",
              file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
