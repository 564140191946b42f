"""Study files (TOML): reading, validation and the plan of samples.

Every problem is a :class:`StudyError` naming the file, the key and what is wrong, raised
before anything runs. The format (all keys but ``study.name`` optional)::

    [study]
    name = "seeds"                      # names the default output folder out/studies/<name>
    description = "..."
    systems = ["default"]               # "default" = target/fmu/default.ssp; else .ssp paths
                                        # relative to the study file
    robots = ["table_one", "panda"]     # each sets `robot` on every instance (score --robot)
    estimators = ["ekf", "kf", "fd_butterworth", "fd"]   # scored instances (score --estimators)
    seeds = 64                          # seeds per point: first_seed .. first_seed + 63
    first_seed = 1                      # (or seeds = [3, 7, 11])
    seed_parameters = ["plant.seed", "trajectory.seed"]  # what a seed sets
    stop_time = 20.0
    step = 0.001
    skip_initial = 0.5                  # metrics: the first 0.5 s are not scored
    max_lag = 0.1                       # metrics: lags searched within ±0.1 s
    sample_timeout = 600.0              # s; a sample running longer fails

    [parameters]                        # fixed overrides of every sample
    "plant.temperature.varying" = false

    [grid]                              # every combination of these
    "plant.encoder.noise_lsb" = [0.5, 1.0, 2.0]

    [lists]                             # varied together: the i-th values of every list
    "plant.K[1]" = [2000.0, 4000.0]
    "plant.K[2]" = [3000.0, 6000.0]

    [random]                            # `draws` seeded random points
    draws = 8
    seed = 42
    [random.parameters]
    "plant.damping_ratio" = { distribution = "uniform", low = 0.05, high = 0.2 }

Distributions: ``uniform`` (low, high), ``loguniform`` (low, high > 0), ``normal`` (mean, std),
``lognormal`` (mean, sigma of the logarithm), ``integers`` (low, high, both included),
``choice`` (values). Draws come from numpy's PCG64 seeded with ``random.seed``, draw after draw,
parameters in name order.

Points are systems × robots × grid × lists × random draws; samples are points × seeds. A
sample's id is a hash of what it runs (system key, robot, overrides, times, estimators,
metric settings): the same sample in another run of the study has the same id.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
import math
import tomllib
from pathlib import Path
from typing import Any

import numpy as np

DEFAULT_SYSTEM = "default"

STUDY_KEYS = {
    "name", "description", "systems", "robots", "estimators", "seeds", "first_seed",
    "seed_parameters", "stop_time", "step", "skip_initial", "max_lag", "sample_timeout",
}
TOP_KEYS = {"study", "parameters", "grid", "lists", "random"}
RANDOM_KEYS = {"draws", "seed", "parameters"}
DISTRIBUTIONS = {
    "uniform": ("low", "high"),
    "loguniform": ("low", "high"),
    "normal": ("mean", "std"),
    "lognormal": ("mean", "sigma"),
    "integers": ("low", "high"),
    "choice": ("values",),
}


class StudyError(ValueError):
    """A study file that cannot be run: the message names the file, the key and why."""


@dataclasses.dataclass(frozen=True)
class Sample:
    """One run of `harness score`."""

    index: int
    id: str
    system: str
    robot: str | None
    seed: int
    point: int
    varied: dict[str, Any]
    params: tuple[str, ...]


@dataclasses.dataclass
class Study:
    """A validated study file."""

    path: Path
    name: str
    description: str
    systems: list[str]
    robots: list[str | None]
    estimators: list[str] | None
    seeds: list[int]
    seed_parameters: list[str]
    stop_time: float
    step: float
    skip_initial: float
    max_lag: float
    sample_timeout: float
    fixed: dict[str, Any]
    grid: dict[str, list[Any]]
    lists: dict[str, list[Any]]
    random_draws: int
    random_seed: int | None
    random_parameters: dict[str, dict[str, Any]]
    # Where each parameter name was given (for error messages): name -> study key.
    origin: dict[str, str] = dataclasses.field(default_factory=dict)

    def varied_names(self) -> list[str]:
        """The parameters that change from point to point, in plan order."""
        return list(self.grid) + list(self.lists) + sorted(self.random_parameters)

    def system_path(self, key: str, default_ssp: Path) -> Path:
        """The file of the system `key` (``default`` → `default_ssp`)."""
        if key == DEFAULT_SYSTEM:
            return default_ssp
        p = Path(key)
        return p if p.is_absolute() else (self.path.parent / p)

    def score_options(self) -> list[str]:
        """The `harness score` options every sample shares."""
        opts = [
            "--stop-time", _fmt(self.stop_time),
            "--step", _fmt(self.step),
            "--skip-initial", _fmt(self.skip_initial),
            "--max-lag", _fmt(self.max_lag),
        ]
        if self.estimators is not None:
            opts += ["--estimators", ",".join(self.estimators)]
        return opts

    def samples(self) -> list[Sample]:
        """Every sample, in plan order (see the module docs)."""
        grid_names = list(self.grid)
        grid_points = list(itertools.product(*(self.grid[n] for n in grid_names))) or [()]
        list_names = list(self.lists)
        n_list = len(next(iter(self.lists.values()))) if self.lists else 1
        draws = self.draws()
        out: list[Sample] = []
        point = 0
        fixed = [_spec(n, v) for n, v in self.fixed.items()]
        for system in self.systems:
            for robot in self.robots:
                for g in grid_points:
                    for k in range(n_list):
                        for d in draws:
                            varied = dict(zip(grid_names, g))
                            varied.update({n: self.lists[n][k] for n in list_names})
                            varied.update(d)
                            for seed in self.seeds:
                                params = tuple(
                                    fixed
                                    + [_spec(n, v) for n, v in varied.items()]
                                    + [_spec(n, seed) for n in self.seed_parameters]
                                )
                                ident = self._sample_id(system, robot, params)
                                out.append(Sample(len(out), ident, system, robot, seed, point,
                                                  dict(varied), params))
                            point += 1
        seen: dict[str, Sample] = {}
        for s in out:
            if s.id in seen:
                raise StudyError(
                    f"{self.path}: samples {seen[s.id].index} and {s.index} are the same run "
                    f"({', '.join(s.params) or 'no overrides'}): a value is listed twice"
                )
            seen[s.id] = s
        return out

    def draws(self) -> list[dict[str, Any]]:
        """The random points (one empty point without [random])."""
        if not self.random_parameters:
            return [{}]
        rng = np.random.Generator(np.random.PCG64(self.random_seed))
        names = sorted(self.random_parameters)
        out = []
        for _ in range(self.random_draws):
            out.append({n: _draw(rng, self.random_parameters[n]) for n in names})
        return out

    def _sample_id(self, system: str, robot: str | None, params: tuple[str, ...]) -> str:
        what = {
            "system": system, "robot": robot, "params": list(params),
            "options": self.score_options(),
        }
        text = json.dumps(what, sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def _fmt(v: Any) -> str:
    """A value as `harness score` reads it (floats: the shortest round-trip decimal)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def _spec(name: str, value: Any) -> str:
    return f"{name}={_fmt(value)}"


def _draw(rng: np.random.Generator, d: dict[str, Any]) -> Any:
    kind = d["distribution"]
    if kind == "uniform":
        return float(rng.uniform(d["low"], d["high"]))
    if kind == "loguniform":
        return float(math.exp(rng.uniform(math.log(d["low"]), math.log(d["high"]))))
    if kind == "normal":
        return float(rng.normal(d["mean"], d["std"]))
    if kind == "lognormal":
        return float(rng.lognormal(d["mean"], d["sigma"]))
    if kind == "integers":
        return int(rng.integers(d["low"], d["high"], endpoint=True))
    values = d["values"]
    return values[int(rng.integers(0, len(values)))]


class _Checker:
    def __init__(self, path: Path):
        self.path = path

    def fail(self, key: str, problem: str) -> StudyError:
        return StudyError(f"{self.path}: {key}: {problem}")

    def table(self, data: dict, key: str, allowed: set[str] | None) -> dict:
        v = data.get(key, {})
        if not isinstance(v, dict):
            raise self.fail(key, f"must be a table, not {_kind(v)}")
        if allowed is not None:
            unknown = sorted(set(v) - allowed)
            if unknown:
                raise self.fail(
                    f"{key}.{unknown[0]}",
                    f"unknown key (known: {', '.join(sorted(allowed))})",
                )
        return v

    def number(self, t: dict, key: str, default: float | None, *, positive=False,
               nonneg=False) -> float:
        full = f"study.{key}"
        if key not in t:
            if default is None:
                raise self.fail(full, "is required")
            return default
        v = t[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.fail(full, f"must be a number, not {_kind(v)}")
        v = float(v)
        if not math.isfinite(v):
            raise self.fail(full, f"must be finite, not {v}")
        if positive and v <= 0:
            raise self.fail(full, f"must be > 0, not {v}")
        if nonneg and v < 0:
            raise self.fail(full, f"must be ≥ 0, not {v}")
        return v

    def string_list(self, t: dict, key: str, full: str, *, allow_string=False) -> list[str] | None:
        if key not in t:
            return None
        v = t[key]
        if allow_string and isinstance(v, str):
            v = [v]
        if not isinstance(v, list) or not v:
            raise self.fail(full, f"must be a non-empty list of strings, not {_kind(v)}")
        for i, x in enumerate(v):
            if not isinstance(x, str) or not x:
                raise self.fail(f"{full}[{i}]", f"must be a non-empty string, not {_kind(x)}")
        dup = _first_duplicate(v)
        if dup is not None:
            raise self.fail(full, f"{dup!r} appears twice")
        return list(v)

    def param_name(self, key: str, name: str) -> None:
        inst, dot, var = name.partition(".")
        if not dot or not inst or not var or "=" in name:
            raise self.fail(key, f"{name!r} is not a parameter name instance.variable")

    def scalar(self, key: str, v: Any) -> Any:
        if isinstance(v, float) and not math.isfinite(v):
            raise self.fail(key, f"must be finite, not {v}")
        if not isinstance(v, (bool, int, float, str)):
            raise self.fail(key, f"must be a number, Boolean or string, not {_kind(v)}")
        return v

    def values(self, key: str, v: Any) -> list[Any]:
        if not isinstance(v, list) or not v:
            raise self.fail(key, f"must be a non-empty list of values, not {_kind(v)}")
        out = [self.scalar(f"{key}[{i}]", x) for i, x in enumerate(v)]
        kinds = {_value_kind(x) for x in out}
        if len(kinds) > 1:
            raise self.fail(key, f"mixes {' and '.join(sorted(kinds))} values")
        dup = _first_duplicate(out)
        if dup is not None:
            raise self.fail(key, f"the value {dup!r} appears twice")
        return out


def _first_duplicate(values: list[Any]) -> Any:
    seen = []
    for x in values:
        if any(type(x) is type(y) and x == y for y in seen):
            return x
        seen.append(x)
    return None


def _value_kind(v: Any) -> str:
    if isinstance(v, bool):
        return "Boolean"
    if isinstance(v, (int, float)):
        return "number"
    return "string"


def _kind(v: Any) -> str:
    if isinstance(v, bool):
        return f"the Boolean {str(v).lower()}"
    if isinstance(v, (int, float)):
        return f"the number {v}"
    if isinstance(v, str):
        return f"the string {v!r}"
    if isinstance(v, list):
        return "a list" if v else "an empty list"
    if isinstance(v, dict):
        return "a table"
    return type(v).__name__


def load_study(path: str | Path) -> Study:
    """Reads and validates a study file (see the module docs)."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise StudyError(f"{path}: cannot read: {e.strerror or e}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise StudyError(f"{path}: not valid TOML: {e}") from None
    return parse_study(data, path)


def parse_study(data: dict, path: Path) -> Study:
    """Validates parsed TOML (`path` names it in errors)."""
    c = _Checker(path)
    unknown = sorted(set(data) - TOP_KEYS)
    if unknown:
        raise c.fail(unknown[0], f"unknown table or key (known: {', '.join(sorted(TOP_KEYS))})")
    if "study" not in data:
        raise c.fail("study", "the [study] table is required")
    st = c.table(data, "study", STUDY_KEYS)
    name = st.get("name")
    if not isinstance(name, str) or not name.strip():
        raise c.fail("study.name", "is required: a non-empty string" if name is None
                     else f"must be a non-empty string, not {_kind(name)}")
    if any(ch in name for ch in "/\\") or name in (".", ".."):
        raise c.fail("study.name", f"{name!r} must not contain a path separator")
    description = st.get("description", "")
    if not isinstance(description, str):
        raise c.fail("study.description", f"must be a string, not {_kind(description)}")
    systems = c.string_list(st, "systems", "study.systems", allow_string=True) or [DEFAULT_SYSTEM]
    for i, s in enumerate(systems):
        if s != DEFAULT_SYSTEM:
            p = Path(s) if Path(s).is_absolute() else path.parent / s
            if not p.exists():
                raise c.fail(f"study.systems[{i}]", f"{p} does not exist")
    robots: list[str | None] = c.string_list(st, "robots", "study.robots") or [None]
    estimators = c.string_list(st, "estimators", "study.estimators")
    first_seed = st.get("first_seed", 1)
    if isinstance(first_seed, bool) or not isinstance(first_seed, int):
        raise c.fail("study.first_seed", f"must be an integer, not {_kind(first_seed)}")
    seeds_v = st.get("seeds", 1)
    if isinstance(seeds_v, list):
        if "first_seed" in st:
            raise c.fail("study.first_seed", "is meaningless when study.seeds is a list")
        if not seeds_v:
            raise c.fail("study.seeds", "must not be an empty list")
        for i, s in enumerate(seeds_v):
            if isinstance(s, bool) or not isinstance(s, int):
                raise c.fail(f"study.seeds[{i}]", f"must be an integer, not {_kind(s)}")
        dup = _first_duplicate(seeds_v)
        if dup is not None:
            raise c.fail("study.seeds", f"the seed {dup} appears twice")
        seeds = list(seeds_v)
    elif isinstance(seeds_v, bool) or not isinstance(seeds_v, int):
        raise c.fail("study.seeds", f"must be a positive integer or a list of integers, "
                                    f"not {_kind(seeds_v)}")
    elif seeds_v < 1:
        raise c.fail("study.seeds", f"must be ≥ 1, not {seeds_v}")
    else:
        seeds = list(range(first_seed, first_seed + seeds_v))
    for s in seeds:
        if not 0 <= s < 2**31:
            raise c.fail("study.seeds", f"the seed {s} is outside 0 .. 2^31 − 1 (an FMI Integer)")
    seed_parameters = c.string_list(st, "seed_parameters", "study.seed_parameters")
    if seed_parameters is None:
        seed_parameters = ["plant.seed", "trajectory.seed"]
    for i, n in enumerate(seed_parameters):
        c.param_name(f"study.seed_parameters[{i}]", n)
    stop_time = c.number(st, "stop_time", 20.0, positive=True)
    step = c.number(st, "step", 1e-3, positive=True)
    if step > stop_time:
        raise c.fail("study.step", f"{step} is longer than study.stop_time {stop_time}")
    skip_initial = c.number(st, "skip_initial", 0.5, nonneg=True)
    if skip_initial >= stop_time:
        raise c.fail("study.skip_initial", f"{skip_initial} leaves nothing of study.stop_time "
                                           f"{stop_time} to score")
    max_lag = c.number(st, "max_lag", 0.1, nonneg=True)
    sample_timeout = c.number(st, "sample_timeout", 600.0, positive=True)

    origin: dict[str, str] = {}
    for n in seed_parameters:
        origin[n] = "study.seed_parameters"

    def claim(name: str, key: str) -> None:
        c.param_name(key, name)
        if name in origin:
            raise c.fail(key, f"{name} is already set by {origin[name]}")
        origin[name] = key

    fixed_t = c.table(data, "parameters", None)
    fixed = {}
    for n, v in fixed_t.items():
        key = f'parameters."{n}"'
        claim(n, key)
        fixed[n] = c.scalar(key, v)
    grid_t = c.table(data, "grid", None)
    grid = {}
    for n, v in grid_t.items():
        key = f'grid."{n}"'
        claim(n, key)
        grid[n] = c.values(key, v)
    lists_t = c.table(data, "lists", None)
    lists = {}
    length = None
    for n, v in lists_t.items():
        key = f'lists."{n}"'
        claim(n, key)
        lists[n] = c.values(key, v)
        if length is None:
            length = (n, len(lists[n]))
        elif len(lists[n]) != length[1]:
            raise c.fail(key, f"has {len(lists[n])} values, lists.\"{length[0]}\" has {length[1]} "
                              "(lists are varied together)")
    random_t = c.table(data, "random", RANDOM_KEYS)
    random_parameters: dict[str, dict[str, Any]] = {}
    draws = 0
    rseed = None
    if random_t:
        params_t = random_t.get("parameters")
        if not isinstance(params_t, dict) or not params_t:
            raise c.fail("random.parameters", "must be a table of at least one parameter")
        draws = random_t.get("draws")
        if isinstance(draws, bool) or not isinstance(draws, int) or draws < 1:
            raise c.fail("random.draws", "is required: a positive integer" if draws is None
                         else f"must be a positive integer, not {_kind(draws)}")
        rseed = random_t.get("seed")
        if isinstance(rseed, bool) or not isinstance(rseed, int) or rseed < 0:
            raise c.fail("random.seed", "is required: every random draw is seeded"
                         if rseed is None else f"must be a non-negative integer, not {_kind(rseed)}")
        for n, d in params_t.items():
            key = f'random.parameters."{n}"'
            claim(n, key)
            random_parameters[n] = _check_distribution(c, key, d)
    if len(seeds) > 1 and not seed_parameters:
        raise c.fail("study.seed_parameters", "is empty: the seeds would all run the same sample")
    study = Study(
        path=path, name=name, description=description, systems=systems, robots=robots,
        estimators=estimators, seeds=seeds, seed_parameters=seed_parameters,
        stop_time=stop_time, step=step, skip_initial=skip_initial, max_lag=max_lag,
        sample_timeout=sample_timeout, fixed=fixed, grid=grid, lists=lists,
        random_draws=draws, random_seed=rseed, random_parameters=random_parameters,
        origin=origin,
    )
    study.samples()  # duplicate samples are refused here
    return study


def _check_distribution(c: _Checker, key: str, d: Any) -> dict[str, Any]:
    if not isinstance(d, dict):
        raise c.fail(key, f"must be a table {{ distribution = ..., ... }}, not {_kind(d)}")
    kind = d.get("distribution")
    if kind not in DISTRIBUTIONS:
        raise c.fail(f"{key}.distribution",
                     f"{kind!r} is not one of {', '.join(DISTRIBUTIONS)}" if kind is not None
                     else f"is required (one of {', '.join(DISTRIBUTIONS)})")
    needed = DISTRIBUTIONS[kind]
    unknown = sorted(set(d) - set(needed) - {"distribution"})
    if unknown:
        raise c.fail(f"{key}.{unknown[0]}", f"is not a parameter of {kind} "
                                            f"(it takes {', '.join(needed)})")
    for k in needed:
        if k not in d:
            raise c.fail(f"{key}.{k}", f"is required by {kind}")
    out = {"distribution": kind}
    if kind == "choice":
        out["values"] = c.values(f"{key}.values", d["values"])
        return out
    for k in needed:
        v = d[k]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise c.fail(f"{key}.{k}", f"must be a finite number, not {_kind(v)}")
        if kind == "integers" and not isinstance(v, int):
            raise c.fail(f"{key}.{k}", f"must be an integer, not {_kind(v)}")
        out[k] = v
    if kind in ("uniform", "loguniform", "integers") and not out["low"] < out["high"]:
        raise c.fail(f"{key}.high", f"must be greater than low ({out['low']})")
    if kind == "loguniform" and out["low"] <= 0:
        raise c.fail(f"{key}.low", f"must be > 0 for loguniform, not {out['low']}")
    if kind == "normal" and out["std"] <= 0:
        raise c.fail(f"{key}.std", f"must be > 0, not {out['std']}")
    if kind == "lognormal" and out["sigma"] <= 0:
        raise c.fail(f"{key}.sigma", f"must be > 0, not {out['sigma']}")
    return out
