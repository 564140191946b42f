"""qddot studies on Dask: seeded Monte Carlo and parameter sweeps of the estimators, each sample
one `harness score` run on a Dask worker (``python -m qddot_study run STUDY.toml``).

Modules: :mod:`.spec` (study files, validation, the plan), :mod:`.task` (what a worker runs),
:mod:`.runner` (checking, the cluster, streaming, resuming), :mod:`.table` (tidy tables and
files), :mod:`.summary` (statistics, box plots), :mod:`.bench` (samples/s, overhead).
"""

from .spec import Sample, Study, StudyError, load_study, parse_study

__all__ = ["Sample", "Study", "StudyError", "load_study", "parse_study"]
