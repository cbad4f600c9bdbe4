"""fractrack: trajectory tracking of differential-drive robots with a Fuzzy-FOPIDF controller.

The simulator, studies, fuzzy engine and fractional operators of the fractrack Rust library on
numpy arrays. SI units everywhere: metres, seconds, radians, newton-metres.

- :func:`run` — one scenario (a path, TOML text or a dict with the scenario file's keys, see
  docs/scenario-file.md) → :class:`RunResult` (``.timeseries``, ``.metrics``, ``.scenario``).
- :func:`study` / :func:`merge` — a study file (docs/studies.md), whole or one shard, and the
  merge of shards → :class:`StudyResult` (``.runs``, ``.failures``, ``.summary``, ``.ranking``).
- :mod:`fractrack.fuzzy` — FLL / FIS / FCL systems evaluated on arrays.
- :mod:`fractrack.frac` — fractional operators and the FOPIDF law on sampled signals.
- :mod:`fractrack.control` — the inner (dynamic) loop stepped from Python.
- :mod:`fractrack.dask` — a study's runs on a dask.distributed cluster.

Errors are :class:`FractrackError` (a ``ValueError``) or one of its subclasses, with the
library's message naming the key and the value. Ctrl-C interrupts a run or a study
(``KeyboardInterrupt``); the GIL is released while Rust computes.
"""

from __future__ import annotations

import os
import pathlib
import tempfile
from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from . import _fractrack
from ._fractrack import (
    ArgumentError,
    ControlError,
    FracError,
    FractrackError,
    FuzzyError,
    ScenarioError,
    StudyError,
    __version__,
)
from ._tables import Table, to_pandas, to_polars

__all__ = [
    "ArgumentError",
    "ControlError",
    "FracError",
    "FractrackError",
    "FuzzyError",
    "RunResult",
    "ScenarioError",
    "StudyError",
    "StudyResult",
    "Table",
    "__version__",
    "merge",
    "run",
    "study",
]

PathLike = Union[str, "os.PathLike[str]"]


def _source(scenario: Union[PathLike, Mapping[str, Any]]) -> Tuple[str, str]:
    """("path", path) or ("text", TOML text) of a scenario argument."""
    if isinstance(scenario, Mapping):
        return "text", _fractrack._dict_to_toml(dict(scenario))
    if isinstance(scenario, os.PathLike):
        return "path", os.fspath(scenario)
    if isinstance(scenario, str):
        if "\n" not in scenario and ("=" not in scenario or os.path.exists(scenario)):
            return "path", scenario
        return "text", scenario
    raise ArgumentError(
        f"scenario = {scenario!r}: expected a path, TOML text or a dict of the scenario file's keys"
    )


@dataclass(frozen=True)
class RunResult:
    """What one run gives back.

    Attributes:
        timeseries: one numpy array per column of ``timeseries.csv`` (docs/timeseries.md), in
            its order: every ``simulation.output_every``-th control step and the last. ``t``
            in s, positions in m, angles in rad, velocities in m/s and rad/s, torques in N·m.
        units: the SI unit of each column (``"1"`` for a pure number).
        metrics: the 13 metrics of ``metrics.json`` (docs/scenarios.md §4), ``None`` for
            "never"; empty for an open-loop run without a reference.
        scenario: the scenario with every default filled in (``scenario.toml`` as a dict).
        incomplete: why the run stopped early (divergence), else ``None``.
        trajectory: the trajectory's name, if any.
        controller: the controller's kind (``"pid"``, …, ``"open-loop"``).
    """

    timeseries: Dict[str, Any]
    units: Dict[str, str]
    metrics: Dict[str, Optional[float]]
    scenario: Dict[str, Any]
    scenario_toml: str
    incomplete: Optional[str]
    trajectory: Optional[str]
    controller: str

    def to_pandas(self) -> Any:
        """The time series as a ``pandas.DataFrame`` (needs pandas)."""
        return to_pandas(self.timeseries)

    def to_polars(self) -> Any:
        """The time series as a ``polars.DataFrame`` (needs polars)."""
        return to_polars(self.timeseries)


def run(scenario: Union[PathLike, Mapping[str, Any]]) -> RunResult:
    """Runs one scenario.

    Args:
        scenario: a scenario file (``pathlib.Path`` or a str naming a file; relative paths in
            it start from its directory), TOML text, or a dict with the scenario file's keys
            (docs/scenario-file.md; relative paths start from the current directory).

    Returns:
        a :class:`RunResult`. A run that diverges is not an error: see ``incomplete``.

    Raises:
        ScenarioError: the scenario cannot be read or built (the message names key and value).
        KeyboardInterrupt: Ctrl-C during the run.
    """
    kind, source = _source(scenario)
    columns, metrics, incomplete, filled, trajectory, controller = _fractrack._run(kind, source)
    return RunResult(
        timeseries={name: values for name, _, values in columns},
        units={name: unit for name, unit, _ in columns},
        metrics=dict(metrics),
        scenario=_fractrack._toml_to_dict(filled),
        scenario_toml=filled,
        incomplete=incomplete,
        trajectory=trajectory,
        controller=controller,
    )


@dataclass(frozen=True)
class StudyResult:
    """The tables of a study, or of one shard of it (docs/studies.md §4).

    Attributes:
        runs: one row per run (run, replicate, seed, the grid and random values, status, the
            13 metrics; NaN for "none").
        failures: one row per run that is not ``ok`` (run, status, message).
        summary: one row per cell and metric (n, mean, sd, median, percentiles, 95 % CI);
            ``None`` for a shard.
        ranking: one row per group and controller (mean rank, p_best, paired differences,
            Wilcoxon p-values with Holm's adjustment); ``None`` for a shard.
        shard: ``(k, n)`` for a shard, else ``None``.
        files: the shard directory's files (name → bytes), what :func:`merge` needs.
    """

    runs: Table
    failures: Table
    summary: Optional[Table]
    ranking: Optional[Table]
    shard: Optional[Tuple[int, int]] = None
    files: Dict[str, bytes] = field(default_factory=dict, repr=False)


_SHARD_FILES = ("study.toml", "runs.csv", "runs.parquet", "failures.csv", "shard.txt")


def _tables(directory: str, shard: Optional[Tuple[int, int]], keep_files: bool) -> StudyResult:
    t = _fractrack._read_tables(directory)
    conv = lambda x: None if x is None else Table(x)  # noqa: E731
    files: Dict[str, bytes] = {}
    if keep_files:
        for name in _SHARD_FILES:
            p = pathlib.Path(directory, name)
            if p.exists():
                files[name] = p.read_bytes()
    return StudyResult(
        runs=Table(t["runs"]),
        failures=Table(t["failures"]),
        summary=conv(t["summary"]),
        ranking=conv(t["ranking"]),
        shard=shard,
        files=files,
    )


def _study_source(study: Union[PathLike, str]) -> Tuple[Optional[str], str]:
    """(text or None, origin path) of a study argument."""
    if isinstance(study, os.PathLike) or (isinstance(study, str) and "\n" not in study):
        return None, os.path.abspath(os.fspath(study))
    return study, os.path.abspath("<study>.toml")


def _parse_shard(shard: Union[None, str, Tuple[int, int]]) -> Optional[Tuple[int, int]]:
    if shard is None:
        return None
    if isinstance(shard, str):
        ks, _, ns = shard.partition("/")
        try:
            return int(ks), int(ns)
        except ValueError:
            raise ArgumentError(f"shard = {shard!r}: expected 'K/N' with 0 <= K < N") from None
    k, n = shard
    return int(k), int(n)


def study(
    study: Union[PathLike, str],
    shard: Union[None, str, Tuple[int, int]] = None,
    threads: Optional[int] = None,
) -> StudyResult:
    """Runs a study (docs/studies.md), or one shard of it, in parallel threads.

    Args:
        study: a study file, or the text of one (relative paths start from the current
            directory).
        shard: ``(k, n)`` or ``"k/n"``: only the runs with ``run mod n = k`` (no statistics;
            join shards with :func:`merge`).
        threads: worker threads (default: one per core; the results do not depend on it).

    Returns:
        a :class:`StudyResult`: the tables ``fractrack study`` writes, read back (the runs'
        time series are not kept: re-run one with :func:`run` on its scenario).

    Raises:
        StudyError: the study file is invalid (the message names the key and value).
        KeyboardInterrupt: Ctrl-C (the runs in flight stop within a second of simulated time).
    """
    text, origin = _study_source(study)
    sh = _parse_shard(shard)
    with tempfile.TemporaryDirectory(prefix="fractrack-study-") as d:
        _fractrack._study(text, origin, d, sh, threads)
        return _tables(d, sh, keep_files=sh is not None)


def merge(shards: Sequence[Union[StudyResult, PathLike]]) -> StudyResult:
    """Merges the shards of one study into the tables of the whole study.

    Args:
        shards: :class:`StudyResult` s of :func:`study` with ``shard=``, or shard directories
            written by ``fractrack study --shard K/N``; together they must cover every run once.

    Returns:
        the :class:`StudyResult` of the whole study: equal, value for value, to what
        :func:`study` gives without ``shard``.

    Raises:
        StudyError: shards of another study, overlapping or missing shards.
    """
    with tempfile.TemporaryDirectory(prefix="fractrack-merge-") as d:
        dirs: List[str] = []
        for i, s in enumerate(shards):
            if isinstance(s, StudyResult):
                if not s.files:
                    raise ArgumentError(f"shards[{i}]: not a shard (study(..., shard=(k, n)))")
                sd = os.path.join(d, f"shard-{i}")
                os.makedirs(sd)
                for name, data in s.files.items():
                    pathlib.Path(sd, name).write_bytes(data)
                dirs.append(sd)
            else:
                dirs.append(os.fspath(s))
        out = os.path.join(d, "merged")
        _fractrack._merge(dirs, out)
        return _tables(out, None, keep_files=False)


from . import control, frac, fuzzy  # noqa: E402  (submodules use the names above)
