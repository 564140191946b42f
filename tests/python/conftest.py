"""Fixtures of the fmpy-based tests (tests/python/test_*.py except test_pinocchio.py).

The FMUs under test are the packed ones in target/fmu (``cargo run --release -p harness --
pack``; .ci/test-all packs before pytest). A missing FMU fails the test that needs it with a
message saying how to make it, instead of skipping.
"""

from __future__ import annotations

import shutil
import time
import zipfile

import pytest

import qddot_fmpy as q


SYSTEMS = ("default.ssp", "calibration.ssp")


def _consistent(paths) -> bool:
    """True when default.ssp and calibration.ssp embed exactly the three .fmu files beside
    them."""
    for ssp in SYSTEMS:
        with zipfile.ZipFile(paths[ssp]) as z:
            for m in q.MODELS:
                if z.read(f"resources/{m}.fmu") != paths[m].read_bytes():
                    return False
    return True


@pytest.fixture(scope="session")
def packed(tmp_path_factory):
    """A snapshot of the three FMUs, default.ssp and calibration.ssp of target/fmu, taken once
    per session.

    Fails clearly when `harness pack` did not run. The snapshot keeps a session consistent
    while someone else repacks target/fmu; the SSPs must embed the same FMUs as the files
    beside them (a pack in progress is waited for).
    """
    src = {m: q.fmu_path(m) for m in q.MODELS}
    for ssp in SYSTEMS:
        src[ssp] = q.fmu_dir() / ssp
    missing = [str(p) for p in src.values() if not p.is_file()]
    if missing:
        pytest.fail(
            "packed FMUs missing: " + ", ".join(missing)
            + f"\nmake them with `{q.PACK_COMMAND}` (run from the repository root)",
            pytrace=False,
        )
    dst_dir = tmp_path_factory.mktemp("fmu")
    for attempt in range(30):
        dst = {k: dst_dir / p.name for k, p in src.items()}
        for k, p in src.items():
            shutil.copyfile(p, dst[k])
        if _consistent(dst):
            return dst
        time.sleep(2)
    pytest.fail(
        f"{src['default.ssp']} or {src['calibration.ssp']} does not embed the .fmu files beside it; "
        f"repack with `{q.PACK_COMMAND}`",
        pytrace=False,
    )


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
