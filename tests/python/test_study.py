"""Studies on Dask (`python -m qddot_study`, harness/python): the same tidy table from a
LocalCluster of 2 workers, from a real `dask scheduler` with two `dask worker` processes on
127.0.0.1, and from `harness score` run by hand; a worker killed mid-sample; resuming an
interrupted study; refusing malformed study files before anything runs; a worker with other
FMUs refused; the summary's statistics.

Samples are short (2–3 s simulated, ~0.1 s each) so the file stays within ~1 minute.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

import study_support as s


GRID = {"plant.encoder.noise_lsb": [0.5, 3.0]}
ESTIMATORS = ("ekf", "kf", "fd")
JOINTS = 7


def _by_hand(ssp: Path, sample: dict, tmp: Path, estimators=ESTIMATORS, stop_time=2.0) -> dict:
    """`harness score` for a planned sample, the command written out here."""
    out = tmp / f"hand-{sample['id']}.json"
    cmd = [s.harness(), "score", str(ssp), "--no-pack", "--quiet", "--json", str(out),
           "--stop-time", str(stop_time), "--estimators", ",".join(estimators)]
    for p in sample["params"]:
        cmd += ["--param", p]
    subprocess.run(cmd, check=True, timeout=120, capture_output=True)
    return json.loads(out.read_text())


def _assert_table_matches(rows: list[dict], reports: dict[str, dict], samples: list[dict]):
    assert len(rows) == len(samples) * len(ESTIMATORS) * JOINTS
    keys = {(r["sample_id"], r["estimator"], r["joint"]) for r in rows}
    assert len(keys) == len(rows), "a (sample, estimator, joint) appears twice"
    for r in rows:
        rep = reports[r["sample_id"]]["estimators"][r["estimator"]]
        j = int(r["joint"]) - 1
        for q in ("qd", "qdd"):
            for m in ("rmse", "max_error", "lag", "consistency", "claimed_std"):
                want = rep[q][j][m]
                got = r[f"{q}_{m}"]
                if want is None:
                    assert got == "", (r["sample_id"], r["estimator"], q, m)
                else:
                    assert float(got) == want, (r["sample_id"], r["estimator"], r["joint"], q, m)


def test_local_cluster_real_cluster_and_by_hand_give_one_table(packed, tmp_path):
    ssp = packed["default.ssp"]
    study = s.write_study(tmp_path / "t.toml", ssp, grid=GRID)
    local = tmp_path / "local"
    p = s.cli("run", str(study), "--workers", "2", "--out", str(local), "--no-progress")
    assert "4 samples run" in p.stdout and "on 2 workers" in p.stdout, p.stdout
    with s.dask_cluster(tmp_path / "cluster", 2) as (sched_file, _, _):
        cluster = tmp_path / "cluster_out"
        p = s.cli("run", str(study), "--scheduler-file", str(sched_file), "--out", str(cluster),
                  "--no-progress")
        assert "on 2 workers" in p.stdout, p.stdout
    a = (local / "results.csv").read_bytes()
    assert a == (cluster / "results.csv").read_bytes()
    assert pq.read_table(local / "results.parquet").equals(pq.read_table(cluster / "results.parquet"))
    # Both clusters spread the samples over both workers.
    for out in (local, cluster):
        assert len({r["worker"] for r in s.read_csv(out / "samples.csv")}) == 2
    plan = json.loads((local / "plan.json").read_text())
    samples = plan["samples"]
    assert len(samples) == 4
    assert {tuple(x["params"]) for x in samples} == {
        (f"plant.encoder.noise_lsb={v}", f"plant.seed={k}", f"trajectory.seed={k}")
        for v in (0.5, 3.0) for k in (1, 2)
    }
    reports = {x["id"]: _by_hand(ssp, x, tmp_path) for x in samples}
    rows = s.read_csv(local / "results.csv")
    _assert_table_matches(rows, reports, samples)
    # The seeds and the noise level change the numbers (the overrides reach the run).
    rmse = {(r["sample"], r["estimator"], r["joint"]): float(r["qdd_rmse"]) for r in rows}
    assert rmse[("0", "kf", "1")] != rmse[("1", "kf", "1")]
    assert rmse[("0", "kf", "1")] != rmse[("2", "kf", "1")]
    # Parquet holds the same numbers as the CSV.
    t = pq.read_table(local / "results.parquet").to_pylist()
    assert [x["qdd_rmse"] for x in t] == [float(r["qdd_rmse"]) for r in rows]
    # The summary: medians and intervals over the table's rows.
    summary = json.loads((local / "summary.json").read_text())
    for e in summary["rmse"]:
        vals = [float(r["qd_rmse"]) for r in rows
                if r["estimator"] == e["estimator"] and int(r["joint"]) == e["joint"]
                and int(r["point"]) == e["point"]]
        assert e["qd"]["n"] == len(vals) == 2
        assert e["qd"]["median"] == pytest.approx(float(np.median(vals)), rel=1e-12)
        lo, hi = e["qd"]["ci95"]
        assert min(vals) <= lo <= e["qd"]["median"] <= hi <= max(vals)
    ratios = [e for e in summary["ekf_kf_ratio"] if e["estimator"] == "ekf/kf"]
    assert len(ratios) == 2 * JOINTS
    r0 = ratios[0]
    vals = [float(a["qdd_rmse"]) / float(b["qdd_rmse"]) for a in rows for b in rows
            if a["sample"] == b["sample"] and a["joint"] == b["joint"] == str(r0["joint"])
            and int(a["point"]) == r0["point"] and a["estimator"] == "ekf" and b["estimator"] == "kf"]
    assert r0["qdd"]["median"] == pytest.approx(float(np.median(vals)), rel=1e-12)
    for f in summary["figures"]:
        assert (local / f).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "EKF/KF" in (local / "summary.md").read_text()


def test_a_worker_killed_mid_sample_loses_and_repeats_no_sample(packed, tmp_path):
    ssp = packed["default.ssp"]
    n = 10
    study = s.write_study(tmp_path / "k.toml", ssp, seeds=n, stop_time=3.0)
    out = tmp_path / "out"
    with s.dask_cluster(tmp_path / "cluster", 2, nanny=False) as (sched_file, workers, address):
        run = subprocess.Popen(
            [sys.executable, "-m", "qddot_study", "run", str(study), "--scheduler-file",
             str(sched_file), "--out", str(out), "--no-progress", "--timeout", "200"],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=s.env(), cwd=s.REPO)
        try:
            victim = workers[0]

            def running_sample():
                if run.poll() is not None:
                    raise AssertionError(f"the study ended before a sample ran on the worker: "
                                         f"{run.stderr.read()}")
                for c in s.children(victim.pid):
                    cmd = s.cmdline(c)
                    if "score" in cmd:
                        return c, cmd
                return None

            child, cmd = s.wait_for("a sample running on worker 0", running_sample, 120, 0.005)
            victim.send_signal(signal.SIGKILL)
            victim.wait(timeout=10)
            stdout, stderr = run.communicate(timeout=200)
        finally:
            if run.poll() is None:
                run.kill()
                run.wait(timeout=10)
        assert run.returncode == 0, stderr
        # The orphaned `harness score` of the dead worker exits by itself (--exit-with-parent).
        s.wait_for("the dead worker's harness process to exit", lambda: not s.alive(child), 10)
    rows = s.read_csv(out / "results.csv")
    assert len(rows) == n * len(ESTIMATORS) * JOINTS
    assert len({(r["sample_id"], r["estimator"], r["joint"]) for r in rows}) == len(rows)
    samples = s.read_csv(out / "samples.csv")
    assert sorted(int(r["seed"]) for r in samples) == list(range(1, n + 1))
    # The interrupted sample ran again, on the surviving worker.
    seed = next(a.split("=")[1] for a in cmd if a.startswith("plant.seed="))
    killed = next(r for r in samples if r["seed"] == seed)
    assert killed["worker"] == address[workers[1].pid] != address[victim.pid]
    assert len(list((out / "parts").glob("*.json"))) == n


def test_an_interrupted_study_resumes_without_rerunning_finished_samples(packed, tmp_path):
    ssp = packed["default.ssp"]
    n = 12
    study = s.write_study(tmp_path / "r.toml", ssp, seeds=n, stop_time=3.0)
    out = tmp_path / "out"
    run = subprocess.Popen(
        [sys.executable, "-m", "qddot_study", "run", str(study), "--workers", "2", "--out",
         str(out), "--no-progress"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=s.env(), cwd=s.REPO,
        start_new_session=True)
    try:
        s.wait_for("three finished samples",
                   lambda: len(list((out / "parts").glob("*.json"))) >= 3 if (out / "parts").is_dir() else False,
                   120, 0.01)
    finally:
        # The whole study at once (client, workers, harness processes): a power cut.
        os.killpg(run.pid, signal.SIGKILL)
        run.wait(timeout=10)
    before = {p.name: p.read_bytes() for p in (out / "parts").glob("*.json")}
    assert 3 <= len(before) < n, "the study finished before it was interrupted"
    p = s.cli("run", str(study), "--workers", "2", "--out", str(out), "--no-progress")
    done = int(p.stdout.split("(")[1].split(" already done")[0])
    assert done == len(before)
    assert f"{n - done} samples run" in p.stdout
    for name, data in before.items():
        assert (out / "parts" / name).read_bytes() == data, f"{name} ran again"
    rows = s.read_csv(out / "results.csv")
    assert len(rows) == n * len(ESTIMATORS) * JOINTS
    assert len({(r["sample_id"], r["estimator"], r["joint"]) for r in rows}) == len(rows)
    assert [int(r["sample"]) for r in rows] == sorted(int(r["sample"]) for r in rows)
    # A finished study runs nothing when started again.
    p = s.cli("run", str(study), "--workers", "1", "--out", str(out), "--no-progress")
    assert f"0 samples run ({n} already done" in p.stdout
    # Another study in the same folder is refused, before anything runs.
    other = s.write_study(tmp_path / "other.toml", ssp, seeds=n, stop_time=2.0)
    p = s.cli("run", str(other), "--workers", "1", "--out", str(out), check=False)
    assert p.returncode == 2 and "holds another study" in p.stderr, p.stderr
    assert (out / "results.csv").read_text().count("\n") == len(rows) + 1


BAD = [
    ("[study]\nname = 't'\nseedz = 3\n", "study.seedz: unknown key"),
    ("[study]\nseeds = 3\n", "study.name: is required"),
    ("[study]\nname = 't'\nseeds = 0\n", "study.seeds: must be ≥ 1"),
    ("[study]\nname = 't'\nstop_time = 'long'\n", "study.stop_time: must be a number, not the string 'long'"),
    ("[study]\nname = 't'\n[grid]\n'plant.K[1]' = []\n", 'grid."plant.K[1]": must be a non-empty list'),
    ("[study]\nname = 't'\n[grid]\n'plant.K[1]' = [1.0, 'x']\n", 'grid."plant.K[1]": mixes number and string'),
    ("[study]\nname = 't'\n[lists]\n'plant.K[1]' = [1.0, 2.0]\n'plant.K[2]' = [1.0]\n",
     'lists."plant.K[2]": has 1 values'),
    ("[study]\nname = 't'\n[grid]\n'plant.seed' = [1, 2]\n", 'grid."plant.seed": plant.seed is already set by study.seed_parameters'),
    ("[study]\nname = 't'\n[random]\ndraws = 2\n[random.parameters]\n'plant.K[1]' = { distribution = 'uniform', low = 1.0, high = 2.0 }\n",
     "random.seed: is required"),
    ("[study]\nname = 't'\n[random]\ndraws = 2\nseed = 1\n[random.parameters]\n'plant.K[1]' = { distribution = 'gauss', mean = 1.0 }\n",
     'random.parameters."plant.K[1]".distribution: \'gauss\' is not one of'),
    ("[study]\nname = 't'\n[random]\ndraws = 2\nseed = 1\n[random.parameters]\n'plant.K[1]' = { distribution = 'uniform', low = 2.0, high = 1.0 }\n",
     'random.parameters."plant.K[1]".high: must be greater than low'),
    ("[study]\nname = 't'\nsystems = ['missing.ssp']\n", "study.systems[0]: "),
    ("[study]\nname = 't'\n[parameters]\n'plant' = 1\n", 'parameters."plant": \'plant\' is not a parameter name'),
    ("[study\nname = 't'\n", "not valid TOML"),
    # Found by `harness score --check` on the system, named by their study key:
    ("[study]\nname = 't'\n[grid]\n'plant.stiffness' = [1.0, 2.0]\n", 'grid."plant.stiffness": plant has no variable "stiffness"'),
    ("[study]\nname = 't'\n[parameters]\n'plant.encoder.bits' = 12.5\n", 'parameters."plant.encoder.bits": invalid digit'),
    ("[study]\nname = 't'\n[parameters]\n'plant.q[1]' = 0.5\n", 'parameters."plant.q[1]": plant.q[1] is not a parameter'),
    ("[study]\nname = 't'\nrobots = ['table_one', 'ur5e']\n", '"ur5e" is not an item of'),
    # A value of the right type that the plant refuses, at one point of the grid:
    ("[study]\nname = 't'\n[grid]\n'plant.K[1]' = [-5.0, 10000.0]\n",
     'grid."plant.K[1]": the point plant.K[1]=-5.0 is refused: '),
    ("[study]\nname = 't'\nestimators = ['ekf', 'kalman']\n", 'study.estimators: --estimators: "kalman" is neither'),
]


@pytest.mark.parametrize("text,message", BAD, ids=[b[1][:40] for b in BAD])
def test_a_malformed_study_is_refused_naming_the_key_before_anything_runs(packed, tmp_path, text, message):
    if "systems" not in text:
        text = text.replace("[study]\n", f"[study]\nsystems = ['{packed['default.ssp']}']\n", 1)
    study = tmp_path / "bad.toml"
    study.write_text(text)
    out = tmp_path / "out"
    p = s.cli("run", str(study), "--workers", "1", "--out", str(out), "--no-progress",
              check=False, timeout=60)
    assert p.returncode == 2, p.stderr
    assert str(study) in p.stderr and message in p.stderr, p.stderr
    assert not out.exists(), "something was written for a refused study"


def test_a_worker_with_other_fmus_is_refused(packed, tmp_path):
    from qddot_study.runner import plan_study, remote_task_module
    from qddot_study.spec import load_study

    ssp = packed["default.ssp"]
    plan = plan_study(load_study(s.write_study(tmp_path / "g.toml", ssp, seeds=1, stop_time=1.0)),
                      s.harness())
    task = remote_task_module()
    sample = dict(plan.samples[0])
    ok = task.run_sample(sample, ssp.read_bytes())
    assert ok["report"]["fmus"]["FlexibleJointArm"]["guid"] == sample["guids"]["FlexibleJointArm"]
    # The planned GUIDs are another build's: the sample is refused after the run.
    other = dict(sample, guids={**sample["guids"], "FlexibleJointArm": "{not-this-build}"})
    with pytest.raises(task.ForeignFmus, match="FlexibleJointArm: .* instead of {not-this-build}"):
        task.run_sample(other, ssp.read_bytes())
    # A shared path holding another file than the planned one is refused before the run.
    copy = tmp_path / "changed.ssp"
    copy.write_bytes(ssp.read_bytes() + b"\0")
    shared = dict(sample, system_path=str(copy))
    with pytest.raises(task.ForeignFmus, match="SHA-256"):
        task.run_sample(shared, None)
    # Bytes that are not the planned system are refused too.
    with pytest.raises(task.ForeignFmus, match="SHA-256"):
        task.run_sample(dict(sample, system_sha256="0" * 64), ssp.read_bytes())


def test_the_repository_study_files_plan(packed):
    from qddot_study.runner import plan_study
    from qddot_study.spec import load_study

    files = sorted((s.REPO / "harness" / "studies").glob("*.toml"))
    assert files
    for f in files:
        study = load_study(f)
        samples = study.samples()
        assert samples and len({x.id for x in samples}) == len(samples)
    seeds = load_study(s.REPO / "harness" / "studies" / "seeds.toml")
    assert len(seeds.samples()) == 64 and seeds.seeds == list(range(1, 65))
    if s.Path(s.REPO / "target" / "fmu" / "default.ssp").is_file():
        for f in files:
            plan_study(load_study(f), s.harness())


def test_random_draws_are_seeded_and_reproducible(tmp_path):
    from qddot_study.spec import load_study

    text = ("[study]\nname = 'r'\nseeds = 2\n[random]\ndraws = 3\nseed = 11\n[random.parameters]\n"
            "'plant.K[1]' = { distribution = 'loguniform', low = 1000.0, high = 20000.0 }\n"
            "'plant.encoder.bits' = { distribution = 'integers', low = 12, high = 18 }\n")
    f = tmp_path / "r.toml"
    f.write_text(text)
    a, b = load_study(f).samples(), load_study(f).samples()
    assert [x.params for x in a] == [x.params for x in b] and len(a) == 6
    ks = [x.varied["plant.K[1]"] for x in a[::2]]
    assert len(set(ks)) == 3 and all(1000.0 <= k <= 20000.0 for k in ks)
    assert all(isinstance(x.varied["plant.encoder.bits"], int) for x in a)
    f.write_text(text.replace("seed = 11", "seed = 12"))
    assert [x.varied for x in load_study(f).samples()] != [x.varied for x in a]
