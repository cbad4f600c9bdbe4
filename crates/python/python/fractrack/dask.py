"""A study's runs on a ``dask.distributed`` cluster: each task runs one shard of the study
(``run mod n = k``; with as many tasks as runs, one run each) on a worker, and the shards are
merged exactly as ``fractrack study merge`` does, so the tables equal, value for value, those
of :func:`fractrack.study` in one process.

>>> from dask.distributed import Client               # doctest: +SKIP
>>> client = Client("tcp://scheduler:8786")           # doctest: +SKIP
>>> result = fractrack.dask.study("studies/robustness.toml", client)   # doctest: +SKIP

The workers need ``fractrack`` installed and the files the study names (its base scenario,
trajectory and FIS files: absolute paths are sent as they are) at the same paths.
"""

import os as _os
import pathlib as _pathlib
import tempfile as _tempfile
import typing as _t

from . import StudyResult as _StudyResult
from . import _fractrack, _study_source
from . import merge as _merge

__all__ = ["study", "run_shard"]


def run_shard(text: str, origin: str, k: int, n: int, threads: _t.Optional[int] = None) -> _t.Dict[str, bytes]:
    """Runs shard ``k/n`` of the filled-in study ``text`` on this machine; returns the shard
    directory's files (name → bytes). What each dask task calls."""
    with _tempfile.TemporaryDirectory(prefix="fractrack-shard-") as d:
        _fractrack._study(text, origin, d, (k, n), threads)
        return {p.name: p.read_bytes() for p in _pathlib.Path(d).iterdir() if p.is_file()}


def study(
    study: _t.Union[str, "_os.PathLike[str]"],
    client: _t.Any,
    tasks: _t.Optional[int] = None,
    threads_per_task: _t.Optional[int] = 1,
) -> _StudyResult:
    """Runs a study on the dask cluster of ``client`` and merges its shards.

    Args:
        study: a study file or its text (as :func:`fractrack.study`).
        client: a ``dask.distributed.Client``.
        tasks: number of shards (default: 4 per worker thread, at most one per run).
        threads_per_task: threads each task's runs use (default 1: dask schedules the
            parallelism; ``None``: one per core of the worker).

    Returns:
        the :class:`fractrack.StudyResult` of the whole study.
    """
    text, origin = _study_source(study)
    filled, runs = _fractrack._study_plan(text, origin)
    if tasks is None:
        threads = sum(client.nthreads().values()) or 1
        tasks = 4 * threads
    tasks = max(1, min(int(tasks), max(runs, 1)))
    futures = [
        client.submit(run_shard, filled, origin, k, tasks, threads_per_task, pure=False)
        for k in range(tasks)
    ]
    parts = client.gather(futures)
    shards = [
        _StudyResult(runs={}, failures={}, warnings={}, summary=None, ranking=None, shard=(k, tasks), files=f)  # type: ignore[arg-type]
        for k, f in enumerate(parts)
    ]
    return _merge(shards)
