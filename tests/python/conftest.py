"""Fixtures of the fmpy-based tests (tests/python/test_*.py except test_pinocchio.py).

The FMUs under test are the packed ones in target/fmu (``cargo run --release -p harness --
pack``; .ci/test-all packs before pytest). A missing FMU fails the test that needs it with a
message saying how to make it, instead of skipping.
"""

from __future__ import annotations

import pytest

import qddot_fmpy as q


@pytest.fixture(scope="session")
def packed():
    """Paths of the three FMUs and default.ssp; fails clearly when `harness pack` did not run."""
    paths = {m: q.fmu_path(m) for m in q.MODELS}
    paths["default.ssp"] = q.fmu_dir() / "default.ssp"
    missing = [str(p) for p in paths.values() if not p.is_file()]
    if missing:
        pytest.fail(
            "packed FMUs missing: " + ", ".join(missing)
            + f"\nmake them with `{q.PACK_COMMAND}` (run from the repository root)",
            pytrace=False,
        )
    return paths


@pytest.fixture(scope="session")
def models(packed):
    """Each FMU unpacked once per session: model name → ``qddot_fmpy.Model``."""
    loaded = {m: q.Model.load(packed[m]) for m in q.MODELS}
    yield loaded
    for m in loaded.values():
        m.cleanup()


@pytest.fixture(scope="session")
def harness_default_gs(packed, tmp_path_factory):
    """The harness's Gauss–Seidel run of default.ssp for 2 s: ``{"inst.var": array}``."""
    out = tmp_path_factory.mktemp("harness_gs")
    return q.run_harness(packed["default.ssp"], out, "--stop-time", "2")
