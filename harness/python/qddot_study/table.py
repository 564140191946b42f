"""The tidy tables of a study and their files.

``results`` has one row per sample × estimator × joint (only what the sample computed: the
same numbers whichever worker or cluster ran it, and the same as `harness score` by hand);
``samples`` has one row per sample with where and how long it ran.

Files of an output folder:

- ``plan.json``: the study's samples, systems (SHA-256, GUIDs); a resumed study must plan the
  same samples on the same systems;
- ``parts/<sample id>.json``: one finished sample (its score report, worker, times), written
  atomically: the record of what is done;
- ``results.csv``: appended one sample at a time as samples finish, rewritten in plan order
  at the start and at the end; ``results.parquet``: rewritten every few seconds and at the
  end; ``samples.csv`` / ``samples.parquet``: at the end.
"""

from __future__ import annotations

import csv
import io
import json
import os
import tempfile
from pathlib import Path
from typing import Any, Iterable

import pyarrow as pa
import pyarrow.parquet as pq

METRICS = ("rmse", "max_error", "lag", "consistency", "claimed_std")
QUANTITIES = ("qd", "qdd")


def metric_columns() -> list[str]:
    return [f"{q}_{m}" for q in QUANTITIES for m in METRICS]


def result_columns(varied: list[str]) -> list[str]:
    return (["sample", "sample_id", "system", "robot", "seed", "point"] + list(varied)
            + ["estimator", "estimator_type", "joint"] + metric_columns())


SAMPLE_COLUMNS = [
    "sample", "sample_id", "system", "robot", "seed", "point", "worker", "score_seconds",
    "process_seconds", "process_cpu_seconds", "task_seconds", "steps", "guids",
]


def result_rows(sample: dict[str, Any], report: dict[str, Any]) -> list[dict[str, Any]]:
    """The tidy rows of one finished sample: estimators in name order, joints 1..n."""
    rows = []
    for name in sorted(report["estimators"]):
        e = report["estimators"][name]
        for j in range(report["joints"]):
            row = {
                "sample": sample["index"], "sample_id": sample["id"],
                "system": sample["system"], "robot": sample["robot"] or "",
                "seed": sample["seed"], "point": sample["point"],
            }
            row.update(sample["varied"])
            row.update({"estimator": name, "estimator_type": e["estimator"], "joint": j + 1})
            for q in QUANTITIES:
                for m in METRICS:
                    v = e[q][j][m]
                    row[f"{q}_{m}"] = None if v is None else float(v)
            rows.append(row)
    return rows


def sample_row(sample: dict[str, Any], part: dict[str, Any]) -> dict[str, Any]:
    r = part["report"]
    return {
        "sample": sample["index"], "sample_id": sample["id"], "system": sample["system"],
        "robot": sample["robot"] or "", "seed": sample["seed"], "point": sample["point"],
        "worker": part["worker"], "score_seconds": r["wall_seconds"]["total"],
        "process_seconds": part["process_seconds"],
        "process_cpu_seconds": part.get("process_cpu_seconds"), "task_seconds": part["task_seconds"],
        "steps": r["steps"],
        "guids": json.dumps({m: f["guid"] for m, f in sorted(r["fmus"].items())}),
    }


def _csv_value(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def csv_text(rows: Iterable[dict[str, Any]], columns: list[str], header: bool) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    if header:
        w.writerow(columns)
    for r in rows:
        w.writerow([_csv_value(r.get(c)) for c in columns])
    return buf.getvalue()


def write_atomic(path: Path, data: bytes | str) -> None:
    """Writes through a temporary file in the same folder renamed into place."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data.encode() if isinstance(data, str) else data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _arrow_type(values: list[Any]) -> pa.DataType:
    vs = [v for v in values if v is not None]
    if vs and all(isinstance(v, bool) for v in vs):
        return pa.bool_()
    if vs and all(isinstance(v, int) and not isinstance(v, bool) for v in vs):
        return pa.int64()
    if vs and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vs):
        return pa.float64()
    if not vs:
        return pa.float64()
    return pa.string()


def arrow_table(rows: list[dict[str, Any]], columns: list[str]) -> pa.Table:
    arrays = {}
    for c in columns:
        values = [r.get(c) for r in rows]
        t = _arrow_type(values)
        if t == pa.float64():
            values = [None if v is None else float(v) for v in values]
        elif t == pa.string():
            values = [None if v is None else str(v) for v in values]
        arrays[c] = pa.array(values, type=t)
    return pa.table(arrays)


def write_parquet(path: Path, rows: list[dict[str, Any]], columns: list[str]) -> None:
    buf = pa.BufferOutputStream()
    pq.write_table(arrow_table(rows, columns), buf)
    write_atomic(path, buf.getvalue().to_pybytes())


def read_part(path: Path) -> dict[str, Any] | None:
    """A finished sample's part file, or None when it is not a complete part."""
    try:
        part = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(part, dict) or "report" not in part or "id" not in part:
        return None
    return part


class Output:
    """An output folder (see the module docs)."""

    def __init__(self, root: Path, varied: list[str]):
        self.root = root
        self.parts = root / "parts"
        self.columns = result_columns(varied)

    def part_path(self, sample_id: str) -> Path:
        return self.parts / f"{sample_id}.json"

    def done(self, planned: dict[str, dict]) -> dict[str, dict]:
        """The finished samples of the plan: id → part (partial writes are removed)."""
        out = {}
        if not self.parts.is_dir():
            return out
        for p in self.parts.iterdir():
            if p.name.startswith("."):
                p.unlink(missing_ok=True)  # a write interrupted before its rename
                continue
            sid = p.stem
            if sid not in planned:
                continue
            part = read_part(p)
            if part is not None and part["id"] == sid:
                out[sid] = part
        return out

    def save_part(self, part: dict[str, Any]) -> bool:
        """Records a finished sample; False when it was already recorded (not counted again)."""
        path = self.part_path(part["id"])
        if path.exists():
            return False
        write_atomic(path, json.dumps(part, indent=1, sort_keys=True))
        return True

    def rows(self, samples: list[dict], parts: dict[str, dict]) -> list[dict[str, Any]]:
        rows = []
        for s in samples:
            if s["id"] in parts:
                rows.extend(result_rows(s, parts[s["id"]]["report"]))
        return rows

    def rewrite_csv(self, samples: list[dict], parts: dict[str, dict]) -> None:
        write_atomic(self.root / "results.csv",
                     csv_text(self.rows(samples, parts), self.columns, header=True))

    def append_csv(self, sample: dict, part: dict) -> None:
        text = csv_text(result_rows(sample, part["report"]), self.columns, header=False)
        with open(self.root / "results.csv", "a", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())

    def write_parquet(self, samples: list[dict], parts: dict[str, dict]) -> None:
        write_parquet(self.root / "results.parquet", self.rows(samples, parts), self.columns)

    def write_samples(self, samples: list[dict], parts: dict[str, dict]) -> None:
        rows = [sample_row(s, parts[s["id"]]) for s in samples if s["id"] in parts]
        write_atomic(self.root / "samples.csv", csv_text(rows, SAMPLE_COLUMNS, header=True))
        write_parquet(self.root / "samples.parquet", rows, SAMPLE_COLUMNS)
