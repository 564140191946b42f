"""The summary of a finished study: ``summary.json``, ``summary.md`` and box plots (PNG).

Per estimator, robot and joint (and point, when the study varies parameters): the number of
samples, the median, the quartiles and interquartile range, and a bootstrap 95 % interval of
the median (percentile bootstrap, :data:`BOOTSTRAP` resamples drawn from PCG64 seeded with
:data:`BOOTSTRAP_SEED`) of the q̇ and q̈ RMSE; the same for the EKF/KF ratio, per sample and
joint the RMSE of each `ekf`-type instance over that of the `kf` instance of the same sample.
"""

from __future__ import annotations

import json
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from .table import result_rows, write_atomic

BOOTSTRAP = 2000
BOOTSTRAP_SEED = 0
QUANTITY_LABEL = {"qd": "q̇ RMSE [rad/s]", "qdd": "q̈ RMSE [rad/s²]"}


def stats(values: list[float], rng_seed: int = BOOTSTRAP_SEED) -> dict[str, Any]:
    """n, median, quartiles, IQR and the bootstrap 95 % interval of the median."""
    x = np.asarray([v for v in values if v is not None and np.isfinite(v)], dtype=float)
    n = int(x.size)
    if n == 0:
        return {"n": 0, "median": None, "q25": None, "q75": None, "iqr": None,
                "ci95": [None, None]}
    q25, med, q75 = (float(v) for v in np.percentile(x, [25, 50, 75]))
    rng = np.random.Generator(np.random.PCG64(rng_seed))
    idx = rng.integers(0, n, size=(BOOTSTRAP, n))
    meds = np.median(x[idx], axis=1)
    lo, hi = (float(v) for v in np.percentile(meds, [2.5, 97.5]))
    return {"n": n, "median": med, "q25": q25, "q75": q75, "iqr": q75 - q25, "ci95": [lo, hi]}


def _point_label(varied: dict[str, Any]) -> str:
    return ", ".join(f"{k}={v}" for k, v in varied.items())


def summarize(samples: list[dict], parts: dict[str, dict]) -> dict[str, Any]:
    """The summary's numbers (the content of summary.json)."""
    by_group: dict[tuple, dict[str, list[float]]] = defaultdict(lambda: {"qd": [], "qdd": []})
    ratio: dict[tuple, dict[str, list[float]]] = defaultdict(lambda: {"qd": [], "qdd": []})
    points: dict[int, str] = {}
    types: dict[str, str] = {}
    for s in samples:
        if s["id"] not in parts:
            continue
        points[s["point"]] = _point_label(s["varied"])
        rows = result_rows(s, parts[s["id"]]["report"])
        robot = s["robot"] or "default"
        kf = {}
        for r in rows:
            types[r["estimator"]] = r["estimator_type"]
            key = (r["estimator"], robot, s["point"], r["joint"])
            for q in ("qd", "qdd"):
                by_group[key][q].append(r[f"{q}_rmse"])
            if r["estimator_type"] == "kf" and (r["estimator"] == "kf" or r["joint"] not in kf):
                kf[r["joint"]] = r
        for r in rows:
            if r["estimator_type"] != "ekf" or r["joint"] not in kf:
                continue
            k = kf[r["joint"]]
            key = (f"{r['estimator']}/{k['estimator']}", robot, s["point"], r["joint"])
            for q in ("qd", "qdd"):
                a, b = r[f"{q}_rmse"], k[f"{q}_rmse"]
                if a is not None and b:
                    ratio[key][q].append(a / b)
    with_points = len(points) > 1

    def entries(groups):
        out = []
        for (est, robot, point, joint), vals in sorted(groups.items()):
            e = {"estimator": est, "robot": robot, "joint": joint}
            if with_points:
                e["point"] = point
                e["point_label"] = points[point]
            for q in ("qd", "qdd"):
                e[q] = stats(vals[q])
            out.append(e)
        return out

    return {
        "format": "qddot-study-summary/1",
        "samples": sum(1 for s in samples if s["id"] in parts),
        "bootstrap": {"resamples": BOOTSTRAP, "seed": BOOTSTRAP_SEED,
                      "interval": "percentile, 95 %, of the median"},
        "estimator_types": types,
        "points": {str(k): v for k, v in sorted(points.items())} if with_points else {},
        "rmse": entries(by_group),
        "ekf_kf_ratio": entries(ratio),
    }


def _fmt(v: float | None) -> str:
    return "—" if v is None else f"{v:.4g}"


def _markdown(study, summary: dict[str, Any], figures: list[str]) -> str:
    lines = [f"# Study {study.name}", ""]
    if study.description:
        lines += [study.description, ""]
    lines += [
        f"{summary['samples']} samples; stop time {study.stop_time} s at {study.step} s; "
        f"seeds {study.seeds[0]}..{study.seeds[-1]} ({len(study.seeds)} per point). "
        f"Each cell: the median over the samples, [the bootstrap 95 % interval of the median "
        f"({BOOTSTRAP} resamples, seed {BOOTSTRAP_SEED})], and the interquartile range. "
        "The numbers of every group are in summary.json.", "",
    ]
    if summary["points"]:
        lines += ["Points:", ""] + [f"- {k}: {v}" for k, v in summary["points"].items()] + [""]
    for title, entries in (("RMSE", summary["rmse"]), ("EKF/KF ratio of the RMSE",
                                                       summary["ekf_kf_ratio"])):
        groups: dict[tuple, list[dict]] = defaultdict(list)
        for e in entries:
            groups[(e["robot"], e.get("point"))].append(e)
        for (robot, point), es in groups.items():
            joints = sorted({e["joint"] for e in es})
            names = list(dict.fromkeys(e["estimator"] for e in es))
            for q in ("qd", "qdd"):
                sym = "q̇" if q == "qd" else "q̈"
                head = f"## {sym} {title}, robot {robot}"
                if point is not None:
                    head += f", point {point} ({summary['points'][str(point)]})"
                lines += [head, "", "| estimator | " + " | ".join(f"joint {j}" for j in joints)
                          + " |", "|---|" + "---|" * len(joints)]
                for name in names:
                    cells = []
                    for j in joints:
                        e = next((x for x in es if x["estimator"] == name and x["joint"] == j),
                                 None)
                        st = e[q] if e else None
                        cells.append("—" if not st or st["median"] is None else
                                     f"{_fmt(st['median'])} [{_fmt(st['ci95'][0])}, "
                                     f"{_fmt(st['ci95'][1])}] IQR {_fmt(st['iqr'])}")
                    lines.append(f"| {name} | " + " | ".join(cells) + " |")
                lines.append("")
    if figures:
        lines += ["## Box plots", ""] + [f"![{f}]({f})" for f in figures] + [""]
    return "\n".join(lines)


def _box_plots(out: Path, samples: list[dict], parts: dict[str, dict]) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data: dict[tuple, list[float]] = defaultdict(list)
    robots, estimators, points, joints = [], [], [], []
    for s in samples:
        if s["id"] not in parts:
            continue
        for r in result_rows(s, parts[s["id"]]["report"]):
            robot = s["robot"] or "default"
            for lst, v in ((robots, robot), (estimators, r["estimator"]),
                           (points, s["point"]), (joints, r["joint"])):
                if v not in lst:
                    lst.append(v)
            for q in ("qd", "qdd"):
                v = r[f"{q}_rmse"]
                if v is not None and np.isfinite(v) and v > 0:
                    data[(robot, q, r["joint"], r["estimator"], s["point"])].append(v)
    files = []
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for robot in robots:
        for q in ("qd", "qdd"):
            fig, axes = plt.subplots(1, len(joints), figsize=(2.2 * len(joints) + 1, 4.2),
                                     sharey=True, squeeze=False)
            width = 0.8 / max(len(points), 1)
            for ax, j in zip(axes[0], joints):
                for pi, p in enumerate(points):
                    vals = [data.get((robot, q, j, e, p), []) for e in estimators]
                    pos = [k + (pi - (len(points) - 1) / 2) * width for k in range(len(estimators))]
                    keep = [(v, x) for v, x in zip(vals, pos) if v]
                    if not keep:
                        continue
                    bp = ax.boxplot([v for v, _ in keep], positions=[x for _, x in keep],
                                    widths=width * 0.9, patch_artist=True, showfliers=True)
                    for b in bp["boxes"]:
                        b.set_facecolor(colors[pi % len(colors)])
                        b.set_alpha(0.6)
                ax.set_yscale("log")
                ax.set_xticks(range(len(estimators)))
                ax.set_xticklabels(estimators, rotation=60, fontsize=8)
                ax.set_title(f"joint {j}", fontsize=9)
                ax.grid(True, axis="y", alpha=0.3)
            axes[0][0].set_ylabel(QUANTITY_LABEL[q])
            if len(points) > 1:
                from matplotlib.patches import Patch

                fig.legend(handles=[Patch(color=colors[k % len(colors)], alpha=0.6,
                                          label=f"point {p}") for k, p in enumerate(points)],
                           loc="upper right", fontsize=8)
            fig.suptitle(f"{QUANTITY_LABEL[q]} per sample, robot {robot}"
                         + (f", {len(points)} points (colours)" if len(points) > 1 else ""))
            fig.tight_layout()
            name = f"box_{q}_rmse_{robot}.png"
            fig.savefig(out / name, dpi=90)
            plt.close(fig)
            files.append(name)
    files += _ratio_plots(out, samples, parts, plt)
    return files


def _ratio_plots(out: Path, samples: list[dict], parts: dict[str, dict], plt) -> list[str]:
    """Per robot: the EKF/KF ratio of the q̇ and q̈ RMSE per joint, one box per sample set."""
    summary = summarize(samples, parts)
    groups: dict[str, dict] = defaultdict(lambda: defaultdict(list))
    for s in samples:
        if s["id"] not in parts:
            continue
        rows = result_rows(s, parts[s["id"]]["report"])
        kf = {r["joint"]: r for r in rows if r["estimator"] == "kf"} or {
            r["joint"]: r for r in rows if r["estimator_type"] == "kf"}
        for r in rows:
            k = kf.get(r["joint"])
            if r["estimator_type"] != "ekf" or k is None:
                continue
            for q in ("qd", "qdd"):
                a, b = r[f"{q}_rmse"], k[f"{q}_rmse"]
                if a is not None and b:
                    groups[s["robot"] or "default"][(q, r["estimator"], r["joint"])].append(a / b)
    files = []
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for robot, data in groups.items():
        ekfs = list(dict.fromkeys(e for _, e, _ in data))
        joints = sorted({j for _, _, j in data})
        fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), squeeze=False)
        width = 0.8 / len(ekfs)
        for ax, q in zip(axes[0], ("qd", "qdd")):
            for k, e in enumerate(ekfs):
                pos = [j + (k - (len(ekfs) - 1) / 2) * width for j in joints]
                bp = ax.boxplot([data.get((q, e, j), []) for j in joints], positions=pos,
                                widths=width * 0.9, patch_artist=True)
                for b in bp["boxes"]:
                    b.set_facecolor(colors[k % len(colors)])
                    b.set_alpha(0.6)
            ax.axhline(1.0, color="grey", lw=0.8, ls="--")
            ax.set_yscale("log")
            ax.set_xticks(joints)
            ax.set_xticklabels([f"joint {j}" for j in joints], fontsize=8)
            ax.set_title(f"{'q̇' if q == 'qd' else 'q̈'} RMSE of the EKF over the KF's", fontsize=10)
            ax.grid(True, axis="y", alpha=0.3)
        from matplotlib.patches import Patch

        fig.legend(handles=[Patch(color=colors[k % len(colors)], alpha=0.6, label=f"{e}/kf")
                            for k, e in enumerate(ekfs)], loc="upper right", fontsize=8)
        fig.suptitle(f"EKF/KF ratio per sample, robot {robot} ({summary['samples']} samples)")
        fig.tight_layout()
        name = f"box_ekf_kf_ratio_{robot}.png"
        fig.savefig(out / name, dpi=90)
        plt.close(fig)
        files.append(name)
    return files


def write_summary(out: Path, study, samples: list[dict], parts: dict[str, dict]) -> dict[str, Any]:
    """Writes summary.json, summary.md and the box plots into `out`; returns the summary."""
    summary = summarize(samples, parts)
    figures = _box_plots(out, samples, parts)
    summary["figures"] = figures
    write_atomic(out / "summary.json", json.dumps(summary, indent=1))
    write_atomic(out / "summary.md", _markdown(study, summary, figures))
    return summary
