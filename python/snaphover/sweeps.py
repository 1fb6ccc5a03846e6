"""Monte Carlo and parameter sweeps: many closed-loop runs on local processes or a Dask cluster.

Each run is independent and deterministic per seed, so a sweep is a bag of tasks in the
``Client.map`` / ``as_completed`` shape of Dask. A task is a plain, picklable
:class:`RunSpec` (the scenario's name or factory, a dict of settings, a seed); the worker
builds the :class:`~snaphover.settings.Scenario` from it, runs it and returns one row (the
settings, the seed, every :meth:`SimResult.summary <snaphover.results.SimResult.summary>`
metric, the status, the wall time, the worker) and the telemetry. A run that raises becomes a row with ``status = "error"`` and the
exception in ``error``; the sweep goes on. The same settings and seed give the same metrics
on every executor, bit for bit (the simulator is deterministic per seed; only ``wall_time``
and ``worker`` differ).

Executors:

* ``executor=None``: a local pool of ``workers`` processes (default one per CPU), started with
  the ``spawn`` method (no fork of a process holding GL and thread state; as with any spawned
  pool, a script must call the sweep under ``if __name__ == "__main__":``). Each worker sets
  ``LP_NUM_THREADS`` (llvmpipe's rasteriser threads) to its share of the CPUs before it
  creates its first GL context, so ``N`` workers do not each start two threads per CPU, and
  renders in turn with the vision instead of ahead on a second thread when it has no CPU to
  spare (:func:`render_overlap`; the telemetry is the same either way; :func:`local_pool`).
* ``executor="sequential"``: every run in this process, one after the other (debugging; the
  reference the other executors are tested against).
* ``executor=client``: a :class:`dask.distributed.Client`, e.g. ``Client("tcp://host:8786")``
  for a cluster started with ``dask scheduler`` / ``dask worker`` (SSH, Kubernetes, HPC job
  queues through ``dask-jobqueue``, cloud) or a ``LocalCluster``. The workers need snaphover
  installed; this machine only needs the scheduler's address.
* any :class:`concurrent.futures.Executor` (it gets ``submit`` calls).

With ``out=DIR`` each finished run leaves ``DIR/runs/<key>.json`` (its row) and, with
``save_telemetry``, ``DIR/runs/<key>.npz`` (:meth:`SimResult.save
<snaphover.results.SimResult.save>`), and the whole table is
written to ``DIR/results.parquet``. ``key`` is a hash of the scenario, the settings and the
seed (:func:`run_key`); a repeated call with the same ``out`` skips every run whose row is
already there (runs that raised are retried), so an interrupted sweep resumes where it stopped.

The extra ``snaphover[sweep]`` (dask[distributed], pandas, pyarrow) provides the table and the
cluster; ``import snaphover`` does not import them (they are imported here, when a sweep runs).

Examples
--------
Two seeds in calm air and in W20 = 5 m/s gusts, 1.1 s each, in this process:

>>> import snaphover as sh
>>> table = sh.sweep("snapshot-2d", seeds=2, grid={"wind.w20": [0.0, 5.0]}, settings={"duration": 1.1},
...                  executor="sequential", progress=False)
>>> table[["wind.w20", "seed", "status"]]
   wind.w20  seed status
0       0.0     0     ok
1       0.0     1     ok
2       5.0     0     ok
3       5.0     1     ok
>>> bool((table["speed_at_1s"] < 1.0).all())      # m/s
True

On a cluster: ``sh.sweep(..., executor=distributed.Client("tcp://host:8786"), out="sweep-2d")``.
"""
from __future__ import annotations

import collections
import concurrent.futures
import dataclasses
import hashlib
import itertools
import json
import math
import multiprocessing
import numbers
import os
import pathlib
import socket
import sys
import time
import traceback
import warnings
import zipfile
import zlib
from typing import (
    TYPE_CHECKING,
    Any,
    Callable,
    Deque,
    Dict,
    Iterable,
    Iterator,
    List,
    Mapping,
    Optional,
    Sequence,
    Tuple,
    Union,
)

if TYPE_CHECKING:  # annotations only: pandas is the sweep extra's; the package's modules are imported where used
    import pandas as pd

    from . import _core
    from .settings import Scenario

__all__ = ["sweep", "RunSpec", "ScenarioRef", "run_key", "run_spec", "expand_grid", "parse_seeds", "parse_grid_values",
           "setting_columns", "check_out_dir", "execute", "local_pool", "llvmpipe_threads", "render_overlap",
           "robustness_table", "SWEEP_COLUMNS", "RESULTS_FILE", "MAX_WORKER_DEATHS"]

#: The table's file inside a sweep's ``out`` directory (Parquet).
RESULTS_FILE = "results.parquet"
#: The columns every sweep table has besides its settings and metrics.
SWEEP_COLUMNS = ("scenario", "seed", "status", "completed", "error", "wall_time", "worker", "key")
# Summary entries that are not metrics (they are columns of their own).
_NOT_METRICS = ("scenario", "status", "seed")
# Entries of a run's row (runs/<key>.json) that are no column of the table: the traceback of a
# run that raised, how often a dead worker made it run again, what its .npz was when written.
_ROW_ONLY = ("traceback", "retries", "npz")
#: On a local process pool, a run charged this many deaths of its worker process becomes an
#: error row instead of being run again (e.g. a crash in native code or the kernel's
#: out-of-memory killer). A death is charged to the run that died (the worker's exit status and
#: the file its run left say which), or, where that cannot be told, to a run that died as the
#: only run in the pool.
MAX_WORKER_DEATHS = 3

#: A scenario as a sweep's task carries it: a name of :data:`snaphover.scenarios.SCENARIOS`, or
#: a picklable factory (a module-level function ``f(seed=..., overrides=...) -> Scenario``).
ScenarioRef = Union[str, Callable[..., "Scenario"]]


@dataclasses.dataclass(frozen=True)
class RunSpec:
    """One run of a sweep, as plain data: picklable, and identified by its ``key``.

    Make one with :func:`run_spec`, which computes the key.

    Attributes
    ----------
    scenario : ScenarioRef
        A name of :data:`snaphover.scenarios.SCENARIOS`, or a picklable factory (a
        module-level function ``f(seed=..., overrides=...) -> Scenario``).
    settings : tuple of (str, object) pairs
        Dotted keys for :meth:`Scenario.set <snaphover.settings.Scenario.set>` and their
        values, sorted by key.
    seed : int
        The run's seed, in [0, 2**64).
    key : str
        :func:`run_key` of the three.

    Examples
    --------
    >>> from snaphover.sweeps import run_spec
    >>> spec = run_spec("snapshot-2d", {"duration": 1.0}, seed=3)
    >>> spec
    RunSpec(scenario='snapshot-2d', settings=(('duration', 1.0),), seed=3, key='9ec0ab4e33c0755f')
    >>> spec.build()
    Scenario('snapshot-2d', seed=3, duration=1.0 s, frames=50)
    """

    scenario: ScenarioRef
    settings: Tuple[Tuple[str, Any], ...]
    seed: int
    key: str

    def build(self) -> Scenario:
        """The scenario of this run: the factory's, with the settings and the seed.

        Returns
        -------
        Scenario
            A new :class:`~snaphover.settings.Scenario`.

        Raises
        ------
        ValueError
            If the scenario's name is unknown or a setting is wrong.
        """
        from . import scenarios

        overrides = dict(self.settings)
        if isinstance(self.scenario, str):
            return scenarios.get(self.scenario, seed=self.seed, overrides=overrides)
        return self.scenario(seed=self.seed, overrides=overrides)


def _scenario_id(scenario: ScenarioRef) -> str:
    if isinstance(scenario, str):
        return scenario
    return f"{getattr(scenario, '__module__', '?')}.{getattr(scenario, '__qualname__', repr(scenario))}"


def _canonical(value: Any) -> Any:
    """``value`` as JSON-stable plain data (NumPy scalars and arrays become numbers and lists)."""
    import numpy as np

    if isinstance(value, (np.bool_,)):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    if isinstance(value, (np.ndarray, list, tuple)):
        return [_canonical(v) for v in (value.tolist() if isinstance(value, np.ndarray) else value)]
    if isinstance(value, Mapping):
        return {str(k): _canonical(v) for k, v in value.items()}
    return value


def run_key(scenario: ScenarioRef, settings: Mapping[str, Any], seed: int) -> str:
    """A run's identity: the first 16 hex digits of SHA-256 over its scenario, settings and seed.

    The settings are sorted by key, their values written as JSON (NumPy values as numbers and
    lists), a factory by its module and qualified name. Equal runs have equal keys in every
    process and on every machine: a sweep's ``out`` directory names its files by them.

    Parameters
    ----------
    scenario : ScenarioRef
        The scenario's name or factory.
    settings : mapping of str to object
        The run's settings by dotted key.
    seed : int
        The run's seed.

    Returns
    -------
    str
        16 lowercase hex digits.

    Examples
    --------
    >>> from snaphover.sweeps import run_key
    >>> run_key("snapshot-2d", {"duration": 1.0}, 3)
    '9ec0ab4e33c0755f'
    >>> run_key("snapshot-2d", {"duration": 1.0}, 4) != run_key("snapshot-2d", {"duration": 1.0}, 3)
    True
    """
    text = json.dumps({"scenario": _scenario_id(scenario), "settings": _canonical(dict(settings)),
                       "seed": int(seed)}, sort_keys=True, allow_nan=True, default=repr)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def run_spec(scenario: ScenarioRef, settings: Mapping[str, Any], seed: int) -> RunSpec:
    """A :class:`RunSpec` with its :func:`run_key`.

    Parameters
    ----------
    scenario : ScenarioRef
        The scenario's name or factory.
    settings : mapping of str to object
        The run's settings by dotted key (NumPy values become plain numbers and lists).
    seed : int
        The run's seed, in [0, 2**64).

    Returns
    -------
    RunSpec
        The task.

    Raises
    ------
    ValueError
        If ``seed`` is not an integer in [0, 2**64).
    """
    from .settings import check_seed

    seed = check_seed(seed)
    settings = {str(k): _canonical(v) for k, v in settings.items()}
    return RunSpec(scenario, tuple(sorted(settings.items())), seed, run_key(scenario, settings, seed))


def expand_grid(grid: Union[None, Mapping[str, Sequence[Any]], Sequence[Mapping[str, Any]]]) -> List[Dict[str, Any]]:
    """The rows of a sweep's grid.

    Parameters
    ----------
    grid : mapping of str to sequence, sequence of mappings, or None
        ``{key: values}`` gives the full product (in key order, the last key fastest); a
        sequence of ``{key: value}`` mappings is taken as the explicit rows; None is one
        empty row.

    Returns
    -------
    list of dict
        The rows, each ``{key: value}``.

    Raises
    ------
    ValueError
        If a grid value is not a list of values (a string counts as one value, not a list),
        a list is empty, a row is not a mapping, or there are no rows.

    Examples
    --------
    >>> from snaphover.sweeps import expand_grid
    >>> expand_grid({"wind.w20": [0, 5], "i2a_mode": ["paper", "accurate"]})    # doctest: +NORMALIZE_WHITESPACE
    [{'wind.w20': 0, 'i2a_mode': 'paper'}, {'wind.w20': 0, 'i2a_mode': 'accurate'},
     {'wind.w20': 5, 'i2a_mode': 'paper'}, {'wind.w20': 5, 'i2a_mode': 'accurate'}]
    >>> expand_grid(None)
    [{}]
    """
    if grid is None:
        return [{}]
    if isinstance(grid, Mapping):
        keys = list(grid)
        values = []
        for k in keys:
            v = grid[k]
            if isinstance(v, (str, bytes)) or not isinstance(v, Iterable):
                raise ValueError(f"grid[{k!r}] must be a list of values, got {v!r}")
            v = list(v)
            if not v:
                raise ValueError(f"grid[{k!r}] is empty")
            values.append(v)
        return [dict(zip(keys, combo)) for combo in itertools.product(*values)]
    rows = []
    for i, row in enumerate(grid):
        if not isinstance(row, Mapping):
            raise ValueError(f"grid row {i} must be a mapping of settings, got {type(row).__name__}")
        rows.append(dict(row))
    if not rows:
        raise ValueError("grid has no rows")
    return rows


def parse_seeds(seeds: Union[int, str, Iterable[int]]) -> List[int]:
    """A sweep's seeds from a count, a range text, a list text or an iterable.

    Parameters
    ----------
    seeds : int, str or iterable of int
        A count ``n`` >= 1 (seeds 0 to n-1), ``"start:stop"`` (start to stop-1; start
        defaults to 0), ``"1,5,9"``, or the seeds themselves.

    Returns
    -------
    list of int
        The seeds, each in [0, 2**64) (:func:`~snaphover.settings.check_seed`).

    Raises
    ------
    ValueError
        If ``seeds`` is a bool, a count below 1, text of another form, empty, has
        duplicates or a seed outside [0, 2**64).

    Examples
    --------
    >>> from snaphover.sweeps import parse_seeds
    >>> parse_seeds(3), parse_seeds("5:8"), parse_seeds("1,5,9")
    ([0, 1, 2], [5, 6, 7], [1, 5, 9])
    """
    from .settings import check_seed

    not_seeds = ValueError(f"seeds must be a count, a range or a list of integers, got {seeds!r}")
    if isinstance(seeds, (bool, bytes, bytearray)):
        raise not_seeds
    if isinstance(seeds, numbers.Integral):
        if seeds < 1:
            raise ValueError(f"a seed count must be at least 1, got {seeds}")
        out = list(range(int(seeds)))
    elif isinstance(seeds, str):
        text = seeds.strip()
        try:
            if ":" in text:
                start, stop = text.split(":", 1)
                out = list(range(int(start or 0), int(stop)))
            else:
                out = [int(s) for s in text.split(",") if s.strip()]
        except ValueError:
            raise ValueError(f"seeds must look like '0:100' or '1,5,9', got {seeds!r}") from None
    elif isinstance(seeds, Iterable):
        out = list(seeds)
    else:
        raise not_seeds
    out = [check_seed(s) for s in out]
    if not out:
        raise ValueError(f"no seeds in {seeds!r}")
    if len(set(out)) != len(out):
        raise ValueError("seeds has duplicates")
    return out


def _scenario_source(scenario: Any) -> Tuple[ScenarioRef, Dict[str, Any]]:
    """A scenario given by name, factory or :class:`Scenario` as (name or factory, settings).

    A Scenario is sent by its library name plus the settings in which it differs from a fresh
    one (found by comparing :meth:`Scenario.settings`); if those cannot be set back by dotted
    key (a texture array, events), ValueError names them."""
    from . import scenarios
    from .settings import Scenario

    if isinstance(scenario, str):
        if scenario not in scenarios.SCENARIOS:
            raise ValueError(f"unknown scenario {scenario!r}; choose one of {sorted(scenarios.SCENARIOS)}")
        return scenario, {}
    if isinstance(scenario, Scenario):
        if scenario.name not in scenarios.SCENARIOS:
            raise ValueError(f"scenario {scenario.name!r} is not in snaphover.scenarios.SCENARIOS; pass a "
                             "module-level factory f(seed=, overrides=) instead, so the workers can build it")
        if scenario.config.texture.size and not pathlib.Path(scenario.texture_source).is_file():
            raise ValueError(f"this {scenario.name} scenario has a texture array ({scenario.texture_source}), which "
                             "cannot be sent to the workers as a setting; save it as an image and pass texture=PATH")
        mine = _flatten(scenario.settings())
        fresh = _flatten(scenarios.get(scenario.name, seed=scenario.seed).settings())
        diff = _try_set({k: v for k, v in mine.items() if k not in ("seed",) and fresh.get(k, _MISSING) != v})
        rebuilt = _flatten(scenarios.get(scenario.name, seed=scenario.seed, overrides=diff).settings())
        wrong = sorted(k for k in mine if k != "seed" and rebuilt.get(k, _MISSING) != mine[k])
        if wrong:
            raise ValueError(f"this {scenario.name} scenario differs from the library one in settings that cannot be "
                             f"sent as dotted keys ({', '.join(wrong[:5])}); pass the name and settings= instead")
        return scenario.name, diff
    if callable(scenario):
        return scenario, {}
    raise ValueError(f"scenario must be a name, a factory or a Scenario, got {type(scenario).__name__}")


_MISSING = object()


def _flatten(settings: Mapping[str, Any], prefix: str = "") -> Dict[str, Any]:
    out: Dict[str, Any] = {}
    for k, v in settings.items():
        if isinstance(v, Mapping):
            out.update(_flatten(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


def _try_set(diff: Mapping[str, Any]) -> Dict[str, Any]:
    """The entries of ``diff`` that Scenario.set takes (the others, e.g. derived read-only
    values such as ``total_frames``, are checked by the comparison of the rebuilt scenario)."""
    from . import scenarios

    ok = {}
    probe = scenarios.get("snapshot-2d")
    for k, v in diff.items():
        if k in ("scenario", "timing"):
            continue
        try:
            probe.copy().set(k, v)
        except (ValueError, TypeError, AttributeError):
            continue
        ok[k] = v
    return ok


# --- the worker side ------------------------------------------------------------------------------
def _worker_name() -> str:
    if "distributed" in sys.modules:
        try:
            from distributed import get_worker

            return get_worker().address
        except (ValueError, ImportError):
            pass
    return f"{socket.gethostname()}:{os.getpid()}"


def execute(spec: RunSpec, keep_telemetry: bool = False) -> Tuple[Dict[str, Any], Any]:
    """Run one task of a sweep, as a worker does.

    Parameters
    ----------
    spec : RunSpec
        The run.
    keep_telemetry : bool, optional
        Return the run's :class:`~snaphover.results.SimResult` too.

    Returns
    -------
    row : dict
        ``scenario``, ``seed``, ``key``, the settings, every summary metric (one named like
        a setting as ``summary.<name>``), ``status``, ``error`` (empty, or the exception as
        ``"Type: message"``, with ``traceback``), ``completed``, ``wall_time`` (s) and
        ``worker``.
    result : SimResult or None
        The telemetry if ``keep_telemetry`` and the run did not raise, else None.

    Notes
    -----
    It never raises: a run that raises becomes a row with ``status = "error"``.
    """
    start = time.perf_counter()
    row: Dict[str, Any] = {"scenario": _scenario_id(spec.scenario), "seed": spec.seed, "key": spec.key}
    row.update(dict(spec.settings))
    result = None
    try:
        scenario = spec.build()
        # A run's own overlap_render setting wins over the worker's choice.
        if _WORKER_RENDER_OVERLAP is not None and "overlap_render" not in dict(spec.settings):
            # The worker's share of the CPUs decides the order of render and vision (the
            # telemetry is the same bit for bit either way; only the speed differs).
            scenario.config.overlap_render = _WORKER_RENDER_OVERLAP
        result = scenario.run()
        summary = result.summary()
        for k, v in summary.items():
            if k not in _NOT_METRICS:
                # A metric named like a setting (``duration``: the setting asks, the summary
                # says when the last frame was) keeps the setting's column.
                row[f"summary.{k}" if k in row else k] = v
        row["status"] = result.status
        row["error"] = ""
    except Exception as exc:  # noqa: BLE001 - a failed run is a row of the table, the sweep goes on
        row["status"] = "error"
        row["error"] = f"{type(exc).__name__}: {exc}"
        row["traceback"] = traceback.format_exc(limit=8)
        result = None
    row["completed"] = row["status"] == "ok"
    row["wall_time"] = time.perf_counter() - start
    row["worker"] = _worker_name()
    return row, (result if keep_telemetry else None)


def llvmpipe_threads(workers: int, cpus: Optional[int] = None) -> int:
    """The llvmpipe rasteriser threads of one of several worker processes: its share of the CPUs.

    Parameters
    ----------
    workers : int
        The number of worker processes.
    cpus : int, optional
        The CPUs (default: this machine's).

    Returns
    -------
    int
        ``cpus // workers``, at least 1.
    """
    cpus = cpus or os.cpu_count() or 1
    return max(1, cpus // max(1, workers))


#: In a sweep worker: whether its runs render ahead on a second thread (None: as each run's
#: settings say). Set by the pool's initializer from the worker's share of the CPUs.
_WORKER_RENDER_OVERLAP: Optional[bool] = None


def render_overlap(workers: int, cpus: Optional[int] = None) -> bool:
    """Whether each of several worker processes should overlap its runs' rendering with their vision.

    A run that overlaps keeps about 1.5 CPUs busy, so with a CPU or more to spare per worker
    it is the faster order; with one CPU per worker or less the second thread only competes
    with the other workers, and rendering in turn (serial) gives the most runs per minute
    (``benchmarks/sweep.py`` measures both). The telemetry is the same either way.

    Parameters
    ----------
    workers : int
        The number of worker processes.
    cpus : int, optional
        The CPUs (default: this machine's).

    Returns
    -------
    bool
        True when there are at least two CPUs per worker.

    Examples
    --------
    >>> from snaphover.sweeps import render_overlap
    >>> render_overlap(1, cpus=2), render_overlap(2, cpus=2)
    (True, False)
    """
    cpus = cpus or os.cpu_count() or 1
    return cpus >= 2 * max(1, workers)


def _init_worker(lp_threads: int, overlap: Optional[bool] = None) -> None:
    global _WORKER_RENDER_OVERLAP
    # Read by Mesa when the process creates its first GL context (none exists yet in a fresh
    # spawned worker); an explicit user setting wins.
    os.environ.setdefault("LP_NUM_THREADS", str(lp_threads))
    _WORKER_RENDER_OVERLAP = overlap


#: The ``per_host`` this Dask worker process was set up for (None: not yet).
_DASK_SETUP: Optional[Dict[str, int]] = None


def _dask_execute(spec: RunSpec, keep_telemetry: bool, per_host: Dict[str, int]) -> Tuple[Dict[str, Any], Any]:
    """:func:`execute` on a Dask worker, set up (:func:`_dask_worker_setup`) before its first
    run: also a worker that a nanny started after one died."""
    global _DASK_SETUP
    if _DASK_SETUP != per_host:
        _dask_worker_setup(per_host)
        _DASK_SETUP = dict(per_host)
    return execute(spec, keep_telemetry)


def _dask_error_text(exc: BaseException) -> str:
    """The row's ``error`` for a Dask future that failed (no run raises through execute)."""
    if type(exc).__name__ == "KilledWorker":
        deaths = getattr(exc, "allowed_failures", None)
        times = f"{deaths + 1} times" if isinstance(deaths, int) else "on every worker it was given"
        return (f"KilledWorker: the worker process died running this run {times} (Dask's "
                f"distributed.scheduler.allowed-failures); not run again: {exc}")
    return f"{type(exc).__name__}: {exc}"


def _dask_worker_setup(workers_per_host: Dict[str, int]) -> str:
    host = socket.gethostname()
    try:
        from distributed import get_worker

        address_host = get_worker().address.split("://")[-1].rsplit(":", 1)[0]
        n = workers_per_host.get(address_host, 1)
    except (ValueError, ImportError):
        n = 1
    _init_worker(llvmpipe_threads(n), render_overlap(n))
    return f"{host}: LP_NUM_THREADS={os.environ['LP_NUM_THREADS']}, overlap_render={_WORKER_RENDER_OVERLAP}"


# --- the client side ------------------------------------------------------------------------------
def _is_dask_client(executor: Any) -> bool:
    return type(executor).__module__.split(".")[0] == "distributed" and hasattr(executor, "map")


def _iter_results(specs: Sequence[RunSpec], executor: Any, workers: Optional[int],
                  keep: bool) -> Iterator[Tuple[Dict[str, Any], Any]]:
    if not specs:
        return
    if executor == "sequential":
        for spec in specs:
            yield execute(spec, keep)
        return
    if _is_dask_client(executor):
        from distributed import as_completed

        info = executor.scheduler_info().get("workers", {})
        per_host: Dict[str, int] = {}
        for address in info:
            host = address.split("://")[-1].rsplit(":", 1)[0]
            per_host[host] = per_host.get(host, 0) + 1
        # pure=False: two runs are never merged by Dask's key (our resume has its own keys).
        # A worker that dies is Dask's to handle: the scheduler runs its runs again on other
        # workers (a nanny starts a new worker) and gives a run up with KilledWorker after
        # distributed.scheduler.allowed-failures deaths; that run is an error row here.
        futures = executor.map(_dask_execute, list(specs), keep_telemetry=keep, per_host=per_host, pure=False)
        spec_of = {future.key: spec for future, spec in zip(futures, specs)}
        for future in as_completed(futures):
            try:
                yield future.result()
            except Exception as exc:  # noqa: BLE001 - (execute returns a run's own errors as its row)
                yield _error_row(spec_of[future.key], _dask_error_text(exc)), None
            future.release()
        return
    if executor is None:
        yield from _drain_pool(local_pool(min(workers or os.cpu_count() or 1, len(specs))), specs, keep, owned=True)
        return
    if isinstance(executor, concurrent.futures.ProcessPoolExecutor):
        yield from _drain_pool(executor, specs, keep, owned=False)
        return
    if isinstance(executor, concurrent.futures.Executor):
        yield from _drain(executor, specs, keep)
        return
    raise ValueError("executor must be None (local processes), 'sequential', a dask.distributed.Client or a "
                     f"concurrent.futures.Executor, got {type(executor).__name__}")


def _check_workers(workers: Any) -> Optional[int]:
    """``workers`` as given to :func:`sweep` or :func:`local_pool`: None (one a CPU) or an
    integer >= 1."""
    if workers is None:
        return None
    if isinstance(workers, bool) or not isinstance(workers, numbers.Integral) or workers < 1:
        raise ValueError(f"workers must be an integer of at least 1 (or None: one a CPU), got {workers!r}")
    return int(workers)


def local_pool(workers: Optional[int] = None, overlap: Optional[bool] = None) -> concurrent.futures.ProcessPoolExecutor:
    """The local executor of :func:`sweep`: worker processes started by ``spawn``.

    Each worker sets ``LP_NUM_THREADS`` to its share of the CPUs (:func:`llvmpipe_threads`)
    before its first GL context. Reuse one pool for many sweeps (``executor=pool``) to start
    the processes once; shut it down with ``pool.shutdown()`` or a ``with`` block.

    Parameters
    ----------
    workers : int, optional
        The number of processes, >= 1 (default: one per CPU).
    overlap : bool, optional
        Whether the workers' runs render ahead on a second thread (default:
        :func:`render_overlap` of the worker count; a run's own ``overlap_render`` setting
        wins).

    Returns
    -------
    concurrent.futures.ProcessPoolExecutor
        The pool (its processes start with its first task).

    Raises
    ------
    ValueError
        If ``workers`` is below 1.
    """
    n = _check_workers(workers) or os.cpu_count() or 1
    if overlap is None:
        overlap = render_overlap(n)
    return concurrent.futures.ProcessPoolExecutor(max_workers=n, mp_context=multiprocessing.get_context("spawn"),
                                                  initializer=_init_worker, initargs=(llvmpipe_threads(n), overlap))


def _error_row(spec: RunSpec, error: str) -> Dict[str, Any]:
    """The row of a run that has no row of its own (its worker died, it was not run)."""
    return {"scenario": _scenario_id(spec.scenario), "seed": spec.seed, "key": spec.key, **dict(spec.settings),
            "status": "error", "completed": False, "error": error, "wall_time": math.nan, "worker": ""}


def _drain(pool: concurrent.futures.Executor, specs: Sequence[RunSpec],
           keep: bool) -> Iterator[Tuple[Dict[str, Any], Any]]:
    futures = {pool.submit(execute, spec, keep): spec for spec in specs}
    try:
        for future in concurrent.futures.as_completed(futures):
            try:
                yield future.result()
            except Exception as exc:  # noqa: BLE001 - e.g. a worker that died: the run's row says so
                yield _error_row(futures[future], f"{type(exc).__name__}: {exc}"), None
    finally:
        for future in futures:
            future.cancel()


def _pool_like(pool: concurrent.futures.ProcessPoolExecutor) -> concurrent.futures.ProcessPoolExecutor:
    """A new process pool made as ``pool`` was: its size, start method and initializer."""
    kwargs: Dict[str, Any] = {"max_workers": _pool_size(pool),
                              "mp_context": getattr(pool, "_mp_context", None) or multiprocessing.get_context("spawn"),
                              "initializer": getattr(pool, "_initializer", None),
                              "initargs": getattr(pool, "_initargs", ())}
    if getattr(pool, "_max_tasks_per_child", None) is not None:   # (Python 3.11+)
        kwargs["max_tasks_per_child"] = pool._max_tasks_per_child  # type: ignore[attr-defined]
    return concurrent.futures.ProcessPoolExecutor(**kwargs)


def _pool_size(pool: concurrent.futures.ProcessPoolExecutor) -> int:
    return max(1, int(getattr(pool, "_max_workers", 0) or os.cpu_count() or 1))


def _times(n: int) -> str:
    return f"{n} time" if n == 1 else f"{n} times"


def _describe(specs: Sequence[RunSpec]) -> str:
    return ", ".join(f"{spec.key} (seed {spec.seed})" for spec in specs)


def _pool_execute(spec: RunSpec, keep_telemetry: bool, marks: str) -> Tuple[Dict[str, Any], Any]:
    """:func:`execute` in a worker of a local pool that leaves ``marks/<pid>`` (the run's key)
    while it runs: if the process dies, the file says which run it was running."""
    mark = os.path.join(marks, str(os.getpid()))
    try:
        with open(mark, "w", encoding="utf-8") as f:
            f.write(spec.key)
    except OSError:
        pass   # (then a death is not traced to its run: each run the pool held is run again alone)
    try:
        return execute(spec, keep_telemetry)
    finally:
        try:
            os.unlink(mark)
        except OSError:
            pass


def _exit_text(code: int) -> str:
    import signal

    if code < 0:
        try:
            return f"killed by {signal.Signals(-code).name}"
        except ValueError:
            return f"killed by signal {-code}"
    return f"exit status {code}"


def _dead_workers(processes: Any, marks: pathlib.Path) -> Dict[str, str]:
    """After a pool broke and was shut down: the runs (by key) whose worker process died of
    itself, each with how ({} if it cannot be told). ProcessPoolExecutor stops the workers
    still alive with SIGTERM, so on POSIX a worker that ended otherwise (another signal,
    os._exit, a crash) is one that died; ``marks/<pid>`` says what it was running."""
    import signal

    found: Dict[str, str] = {}
    if os.name != "posix" or not isinstance(processes, Mapping):
        return found
    for pid, process in list(processes.items()):
        code = getattr(process, "exitcode", None)
        if code is None or code in (0, -signal.SIGTERM):
            continue
        try:
            key = (marks / str(pid)).read_text(encoding="utf-8").strip()
        except OSError:
            continue   # (idle, or died before its run began: not told)
        found[key] = f"pid {pid}, {_exit_text(code)}"
    return found


def _drain_pool(pool: concurrent.futures.ProcessPoolExecutor, specs: Sequence[RunSpec], keep: bool,
                owned: bool) -> Iterator[Tuple[Dict[str, Any], Any]]:
    """The runs on a process pool that outlives its workers: ``(row, result)`` as they finish.

    When a worker process dies, ProcessPoolExecutor fails every run it holds (BrokenProcessPool)
    and takes no more. The runs finished before are kept; those the pool held are run again on
    a new pool made like it (:func:`_pool_like`; ``pool`` itself is shut down then, it cannot
    be used any more). The pool is given at most one run per worker, so the runs it held were
    running. The run that killed its worker is found by the worker's exit status and the file
    its run left (:func:`_pool_execute`, :func:`_dead_workers`) and charged the death; when it
    cannot be told (not POSIX, a worker ended by SIGTERM), each run the pool held is run
    again alone, so that a death then is that run's. A run charged :data:`MAX_WORKER_DEATHS`
    deaths is an error row. After two such runs in a row with no run finished in between, the
    next run is run alone: if it kills its worker too (every worker dies, e.g. a broken GL
    driver), the sweep's rest are error rows, not run; if it finishes, the two were only
    neighbours and the sweep goes on. Rows of runs run again carry ``retries``, the times they
    were."""
    import shutil
    import tempfile
    from concurrent.futures.process import BrokenProcessPool

    size = _pool_size(pool)
    position = {spec.key: i for i, spec in enumerate(specs)}
    queue: Deque[RunSpec] = collections.deque(specs)
    alone: Deque[RunSpec] = collections.deque()    # each run next with no other in the pool
    deaths: Dict[str, int] = {}
    retries: Dict[str, int] = {}
    killers = 0   # runs given up (they killed their workers) since a run last finished
    probe: Optional[RunSpec] = None   # the run run alone after two killers: does every run die?
    made = [pool] if owned else []
    in_flight: Dict[concurrent.futures.Future[Tuple[Dict[str, Any], Any]], RunSpec] = {}
    lost: List[RunSpec] = []
    marks = pathlib.Path(tempfile.mkdtemp(prefix="snaphover-sweep-"))
    # (the pool's own record of its worker processes, pid -> Process: their exit statuses)
    processes = getattr(pool, "_processes", None)

    def finished(spec: RunSpec, row: Dict[str, Any], result: Any) -> Tuple[Dict[str, Any], Any]:
        if retries.get(spec.key):
            row["retries"] = retries[spec.key]
        return row, result

    def outcome(future: concurrent.futures.Future[Tuple[Dict[str, Any], Any]]) -> Optional[Tuple[Dict[str, Any], Any]]:
        spec = in_flight.pop(future)
        try:
            row, result = future.result()
        except BrokenProcessPool:
            lost.append(spec)
            return None
        except Exception as exc:  # noqa: BLE001 - (e.g. a result that does not unpickle): its row says so
            row, result = _error_row(spec, f"{type(exc).__name__}: {exc}"), None
        return finished(spec, row, result)

    def submit(spec: RunSpec) -> None:
        in_flight[pool.submit(_pool_execute, spec, keep, str(marks))] = spec

    def finish(done: Iterable[concurrent.futures.Future[Tuple[Dict[str, Any], Any]]]
               ) -> Iterator[Tuple[Dict[str, Any], Any]]:
        nonlocal killers, probe
        for future in done:
            out = outcome(future)
            if out is not None:
                killers, probe = 0, None   # a run finished: the workers do not all die
                yield out

    try:
        while queue or alone or in_flight:
            broken = False
            try:
                if alone:
                    if not in_flight:
                        submit(alone[0])
                        alone.popleft()
                else:
                    while queue and len(in_flight) < size:
                        submit(queue[0])
                        queue.popleft()
            except BrokenProcessPool:   # it broke since the last wait (its futures say so too)
                broken = True
            lost = []
            done = set() if broken else concurrent.futures.wait(in_flight,
                                                                return_when=concurrent.futures.FIRST_COMPLETED)[0]
            yield from finish(done)
            if not lost and not broken:
                continue
            # A break fails every run the pool holds: the others' futures follow (one that does
            # not within a minute, e.g. submitted as the pool broke, is lost with them).
            done, pending = concurrent.futures.wait(in_flight, timeout=60.0)
            yield from finish(done)
            for future in pending:
                future.cancel()
                lost.append(in_flight.pop(future))
            lost.sort(key=lambda spec: position[spec.key])
            pool.shutdown(wait=True)   # (its worker processes are joined: their exit statuses are known)
            dead = {k: how for k, how in _dead_workers(processes, marks).items() if k in position}
            for mark in marks.iterdir():
                mark.unlink()
            charged = [spec for spec in lost if spec.key in dead]
            if not charged and len(lost) == 1:   # the only run in the pool (e.g. run alone)
                charged = lost
            given_up = []
            for spec in charged:
                deaths[spec.key] = deaths.get(spec.key, 0) + 1
                if deaths[spec.key] >= MAX_WORKER_DEATHS:
                    given_up.append(spec)
            again = [spec for spec in lost if spec not in given_up]
            for spec in again:
                retries[spec.key] = retries.get(spec.key, 0) + 1
            if dead:
                queue.extendleft(reversed(again))   # (the run that died is known: all run as before)
            else:
                alone.extendleft(reversed(again))   # (not known: each alone, a death is then its own)
            for spec in given_up:
                killers += 1
                yield finished(spec, _error_row(
                    spec, f"BrokenProcessPool: the worker process died running this run {_times(deaths[spec.key])}"
                    f" (the last time: {dead.get(spec.key, 'the only run in the pool')}); not run again"), None)
            if probe is not None and any(spec.key == probe.key for spec in charged):
                # The run run alone after the killers died too: every worker dies.
                rest = [spec for spec in (*alone, *queue) if spec.key != probe.key]
                alone.clear()
                queue.clear()
                warnings.warn(f"sweep: {killers} runs in a row killed their worker processes and the next, run "
                              f"alone, killed its worker too; the {len(rest)} runs left are not run (error rows)",
                              RuntimeWarning, stacklevel=4)
                if probe not in given_up:
                    yield finished(probe, _error_row(
                        probe, f"BrokenProcessPool: the worker process died running this run alone, after {killers}"
                        f" runs in a row had killed theirs ({dead.get(probe.key, 'the only run in the pool')}); "
                        "the worker processes keep dying: not run again"), None)
                for spec in rest:
                    yield finished(spec, _error_row(
                        spec, f"BrokenProcessPool: not run: the worker processes keep dying ({killers} runs in a "
                        f"row each killed theirs {_times(MAX_WORKER_DEATHS)}, and the next, run alone, killed its "
                        "worker too)"), None)
                break
            if killers >= 2 and probe is None and (alone or queue):
                # Every worker may be dying (a broken GL driver), or the two killers were only
                # neighbours in the pool: the next run tells, run alone.
                probe = alone.popleft() if alone else queue.popleft()
                alone.appendleft(probe)
            if lost:
                said = f"a worker process of the sweep's pool died with {len(lost)} run(s) in it: {_describe(lost)}"
            else:
                said = "the sweep's process pool is broken (a worker process died)"
            for spec in charged:
                said += (f"; {spec.key} killed its worker ({dead.get(spec.key, 'the only run in the pool')}), "
                         f"{_times(deaths[spec.key])} of {MAX_WORKER_DEATHS}")
                said += ": an error row, not run again" if spec in given_up else ""
            if again:
                said += "; starting a new pool and running " + ("it" if len(again) == 1 else "them") + " again"
                said += "" if dead else (" alone" if len(again) == 1 else ", each alone")
            if not owned and len(made) == 0:
                said += " (the executor given to sweep() is broken: make a new one for the next sweep)"
            warnings.warn(said, RuntimeWarning, stacklevel=4)   # (the caller of sweep())
            if alone or queue:
                pool = _pool_like(pool)
                processes = getattr(pool, "_processes", None)
                made.append(pool)
    finally:
        for future in in_flight:
            future.cancel()
        for made_pool in made:
            made_pool.shutdown(wait=True, cancel_futures=True)
        shutil.rmtree(marks, ignore_errors=True)


def _check_config(config: _core.ClosedLoopConfig) -> None:
    import copy

    import numpy as np

    config = copy.copy(config)
    if config.texture.size == 0:   # the shipped texture is loaded by the worker; any stands in here
        config.texture = np.zeros((2, 2), np.uint8)
    config.validate()


def check_out_dir(out: pathlib.Path) -> None:
    """Check that a directory can take a sweep's output: a sweep adds to its own directory only.

    Parameters
    ----------
    out : pathlib.Path
        The directory.

    Raises
    ------
    ValueError
        Unless ``out`` does not exist, is empty, or is a sweep's directory (it has ``runs/``
        or :data:`RESULTS_FILE`).
    """
    if not out.exists():
        return
    if not out.is_dir():
        raise ValueError(f"out={str(out)!r} exists and is not a directory")
    if any(out.iterdir()) and not (_runs_dir(out).is_dir() or (out / RESULTS_FILE).is_file()):
        raise ValueError(f"out={str(out)!r} is a non-empty directory that is not a sweep's (no runs/ or "
                         f"{RESULTS_FILE}); choose a new or empty directory")


def setting_columns(table: pd.DataFrame) -> List[str]:
    """The setting columns of a sweep table: those between ``scenario`` and ``seed``.

    Parameters
    ----------
    table : pandas.DataFrame
        A table :func:`sweep` returned (or read from its Parquet file).

    Returns
    -------
    list of str
        The settings' dotted keys, in the table's order.

    Raises
    ------
    ValueError
        If the table has no ``scenario`` and ``seed`` columns.
    """
    columns = list(table.columns)
    if "scenario" not in columns or "seed" not in columns:
        raise ValueError("not a sweep table: it has no 'scenario' and 'seed' columns")
    return columns[columns.index("scenario") + 1: columns.index("seed")]


def _runs_dir(out: pathlib.Path) -> pathlib.Path:
    return out / "runs"


def _load_saved(out: pathlib.Path, keys: Optional[Iterable[str]] = None
                ) -> Tuple[Dict[str, Dict[str, Any]], List[Tuple[str, str]]]:
    """The rows already in ``out`` (of ``keys``, default all) that a resume skips, and the
    saved runs found damaged as ``(key, what is wrong)``: those are run again.

    Runs that raised are not done (they are retried; no damage). A row is checked against what
    it recorded of its telemetry (:func:`_file_record`: the ``.npz``'s size and SHA-256) or,
    a row of an older version that recorded nothing, by the ``.npz``'s zip CRCs (when it has
    one: it may have been written without telemetry)."""
    done: Dict[str, Dict[str, Any]] = {}
    damaged: List[Tuple[str, str]] = []
    runs = _runs_dir(out)
    if not runs.is_dir():
        return done, damaged
    wanted = None if keys is None else set(keys)
    for path in sorted(runs.glob("*.json")):
        key = path.stem
        if wanted is not None and key not in wanted:
            continue
        try:
            row = json.loads(path.read_text(encoding="utf-8"))
            if not isinstance(row, dict):
                raise ValueError(f"it holds a {type(row).__name__}, not a row")
            if row.get("key") != key:   # (a file copied or renamed: the row of another run)
                raise ValueError(f"it holds the row of run {row.get('key')!r}")
        except (OSError, ValueError) as exc:   # (json.JSONDecodeError is a ValueError)
            damaged.append((key, f"its runs/{path.name} is unreadable ({type(exc).__name__}: {exc})"))
            continue
        if row.get("status") == "error":
            continue
        problem = _telemetry_problem(runs / f"{key}.npz", row.pop("npz", _MISSING))
        if problem:
            damaged.append((key, problem))
            continue
        done[key] = row
    return done, damaged


def _file_record(path: pathlib.Path) -> Dict[str, Any]:
    """What a row records of its telemetry file: its size (bytes) and SHA-256 (hex)."""
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return {"file": path.name, "bytes": path.stat().st_size, "sha256": digest.hexdigest()}


def _telemetry_problem(path: pathlib.Path, recorded: Any) -> str:
    """What is wrong with the telemetry ``path`` of a row that recorded ``recorded`` of it
    (None: saved without; _MISSING: a row of an older version); "" if nothing."""
    name = f"runs/{path.name}"
    if recorded is None:
        return ""
    if recorded is _MISSING:
        if not path.exists():
            return ""   # (the row does not say whether it saved any)
        try:
            with zipfile.ZipFile(path) as archive:
                bad = archive.testzip()
        except (zipfile.BadZipFile, zlib.error, OSError, EOFError, ValueError) as exc:
            return f"its {name} fails its zip check ({type(exc).__name__}: {exc})"
        return f"its {name} fails its zip check (member {bad} does not match its CRC)" if bad else ""
    if not isinstance(recorded, Mapping) or not {"bytes", "sha256"} <= set(recorded):
        return f"its row's record of {name} is unreadable ({recorded!r})"
    if not path.is_file():
        return f"its {name} is missing"
    size = path.stat().st_size
    if size != recorded["bytes"]:
        return f"its {name} is {size} bytes, its row recorded {recorded['bytes']}"
    if _file_record(path)["sha256"] != recorded["sha256"]:
        return f"its {name} does not match its checksum (SHA-256) recorded in its row"
    return ""


def _write_row(out: pathlib.Path, row: Mapping[str, Any], result: Any) -> None:
    from .results import dumps_json

    runs = _runs_dir(out)
    runs.mkdir(parents=True, exist_ok=True)
    npz = runs / f"{row['key']}.npz"
    if result is not None:
        # The row records the file it goes with: a resume runs the run again if the file
        # is not that one any more (cut short, changed, missing).
        record: Optional[Dict[str, Any]] = _file_record(result.save(npz))
    else:
        record = None
        npz.unlink(missing_ok=True)   # (an older run's, damaged: not this row's)
    tmp = runs / f".{row['key']}.json.tmp"
    tmp.write_text(dumps_json({**row, "npz": record}), encoding="utf-8")
    os.replace(tmp, runs / f"{row['key']}.json")   # the row appears only when complete (resume reads it)


def _table(rows: List[Dict[str, Any]], setting_keys: Sequence[str], order: Sequence[str]) -> pd.DataFrame:
    import numpy as np
    import pandas as pd

    by_key = {r["key"]: r for r in rows}
    ordered = [by_key[k] for k in order if k in by_key]
    frame = pd.DataFrame(ordered)
    for col in SWEEP_COLUMNS:
        if col not in frame:
            frame[col] = np.nan if col == "wall_time" else ""
    metrics = [c for c in frame.columns if c not in SWEEP_COLUMNS and c not in setting_keys and c not in _ROW_ONLY]
    for c in metrics:
        # JSON null (a missing metric, or a run that raised) is NaN; numbers stay numbers.
        frame[c] = pd.to_numeric(frame[c], errors="coerce") if frame[c].dtype == object else frame[c]
    columns = ["scenario", *setting_keys, "seed", *sorted(metrics), "status", "completed", "error",
               "wall_time", "worker", "key"]
    frame = frame[columns].reset_index(drop=True)
    frame["completed"] = frame["completed"].astype(bool)
    frame["seed"] = frame["seed"].astype("uint64")
    return frame


def _columnable(value: Any) -> Any:
    return value if isinstance(value, (bool, int, float, str)) or value is None else json.dumps(_canonical(value))


def sweep(scenario: Any, seeds: Union[int, str, Iterable[int]] = 10,
          grid: Union[None, Mapping[str, Sequence[Any]], Sequence[Mapping[str, Any]]] = None, *,
          settings: Optional[Mapping[str, Any]] = None, executor: Any = None, workers: Optional[int] = None,
          out: Union[None, str, "os.PathLike[str]"] = None, save_telemetry: bool = True,
          progress: bool = True) -> pd.DataFrame:
    """Run a scenario for every grid row and seed: a table of one row per run.

    Parameters
    ----------
    scenario : str, callable or Scenario
        A scenario name (``"snapshot-2d"``), a module-level factory ``f(seed=, overrides=)``
        (:data:`ScenarioRef`), or a :class:`~snaphover.settings.Scenario` of the library (sent
        to the workers as its name plus the settings in which it differs).
    seeds : int, str or iterable of int, optional
        A count ``n`` (seeds 0 to n-1), ``"start:stop"``, or the seeds
        (:func:`parse_seeds`). Default 10.
    grid : mapping of str to sequence, or sequence of mappings, optional
        ``{"wind.w20": [0, 2.5, 5], "resolution": [200, 400]}`` (the full product) or a list
        of dicts (explicit rows): any key :meth:`Scenario.set
        <snaphover.settings.Scenario.set>` takes (:func:`expand_grid`).
    settings : mapping of str to object, optional
        Settings of every run (the grid's win), e.g. ``{"duration": 5.0}``.
    executor : None, "sequential", dask.distributed.Client or concurrent.futures.Executor, optional
        Where the runs go: None (a local process pool, :func:`local_pool`), ``"sequential"``
        (this process, one after the other), a Dask client, or any executor (it gets
        ``submit`` calls).
    workers : int, optional
        With ``executor=None``: the number of processes (default one per CPU, at most one
        per run).
    out : str or os.PathLike, optional
        A directory: each run's row (and telemetry) under ``out/runs/``, the table as
        ``out/results.parquet`` (:data:`RESULTS_FILE`); runs already there are skipped
        (resume; runs that raised are retried). A skipped run's ``.npz`` is checked against
        the size and SHA-256 its row recorded (a row of an older version: the zip's CRCs); a
        damaged or missing one, or an unreadable row, is run again, with a RuntimeWarning
        naming the run and what is wrong.
    save_telemetry : bool, optional
        With ``out``, also save each run's :class:`~snaphover.results.SimResult`
        (``out/runs/<key>.npz``, ~2.5 MB for 10 s). Default True.
    progress : bool, optional
        Show a tqdm bar over the runs. Default True.

    Returns
    -------
    pandas.DataFrame
        One row per run, in grid order, then seed order. Columns: ``scenario``, the settings
        (grid and ``settings`` keys; :func:`setting_columns`), ``seed``, every
        :meth:`SimResult.summary <snaphover.results.SimResult.summary>` metric (NaN where
        missing, and for a run that raised), ``status`` (``"ok"``, the simulator's reason for
        stopping, or ``"error"``), ``completed`` (status is ``"ok"``), ``error`` (the
        exception, empty if none), ``wall_time`` (s, in the worker), ``worker``, ``key``
        (:func:`run_key`). ``table.attrs`` has ``executed`` and ``skipped`` (the runs run now
        and those found in ``out``), ``damaged`` (saved runs found damaged, run again) and
        ``retried`` (runs started again after their worker died, on a local pool).

    Raises
    ------
    ValueError
        Before any run: an unknown scenario, a bad seed list or grid, a setting with a bad
        key or value (checked on every distinct row), a duplicate row, an ``out`` that is
        not a sweep's directory, an unknown executor, ``workers`` not an integer >= 1. A run that fails while running is its
        row's ``error``; the sweep goes on.
    ImportError
        Without the ``sweep`` extra (pandas).

    Notes
    -----
    The runs are submitted seed by seed (every grid row of seed 0, then of seed 1, ...), so
    an interrupted sweep has covered the whole grid for its first seeds. Every executor gives
    the same metrics for the same settings and seed, bit for bit.

    A worker process that dies (a crash in native code, the out-of-memory killer, ``kill``)
    loses no run. On a local pool (``executor=None`` or a ProcessPoolExecutor) the runs
    finished before are kept and those the pool held are run again on a new pool; a run
    whose worker died :data:`MAX_WORKER_DEATHS` times becomes an error row saying so. A Dask
    scheduler runs a dead worker's runs again on other workers itself; a run it gives up on
    (``KilledWorker``) is an error row. Each is said in a RuntimeWarning.

    Examples
    --------
    >>> import snaphover as sh
    >>> table = sh.sweep("snapshot-3d", seeds=[4, 5], settings={"duration": 1.0}, executor="sequential",
    ...                  progress=False)
    >>> list(table["seed"]), list(table["completed"]), table.attrs["executed"]
    ([4, 5], [True, True], 2)
    """
    import pandas as pd  # noqa: F401 - fail here, before any run, if the extra is missing

    name, base = _scenario_source(scenario)
    fixed = {**base, **dict(settings or {})}
    rows_of_grid = expand_grid(grid)
    seed_list = parse_seeds(seeds)
    workers = _check_workers(workers)
    setting_keys: List[str] = list(dict.fromkeys([*fixed, *(k for r in rows_of_grid for k in r)]))
    specs = [run_spec(name, {**fixed, **row}, seed) for row in rows_of_grid for seed in seed_list]
    order = [s.key for s in specs]
    if len(set(order)) != len(order):
        raise ValueError("the grid has duplicate rows (two runs with the same settings and seed)")

    # A misspelt key or a bad value in a grid row fails here, before any run: Scenario.set
    # checks the key and type, ClosedLoopConfig.validate the ranges (what is only found while
    # running becomes that run's row).
    seen = set()
    for spec in specs:
        settings_id = run_key(name, dict(spec.settings), 0)
        if settings_id not in seen:
            seen.add(settings_id)
            try:
                _check_config(spec.build().config)
            except (ValueError, TypeError, AttributeError) as exc:   # (AttributeError: a read-only value)
                raise ValueError(f"settings {dict(spec.settings)}: {type(exc).__name__}: {exc}") from exc
            except Exception:  # noqa: BLE001 - not a settings error (a user factory that fails): its runs say so
                pass

    out_dir = pathlib.Path(out) if out is not None else None
    done: Dict[str, Dict[str, Any]] = {}
    damaged: List[Tuple[str, str]] = []
    if out_dir is not None:
        check_out_dir(out_dir)
        out_dir.mkdir(parents=True, exist_ok=True)
        done, damaged = _load_saved(out_dir, order)
        by_key = {spec.key: spec for spec in specs}
        for key, problem in damaged:
            spec = by_key[key]
            warnings.warn(f"sweep: run {key} (seed {spec.seed}, settings {dict(spec.settings)}) is run again: "
                          f"{problem}", RuntimeWarning, stacklevel=2)
    # Submitted seed by seed (every grid row of seed 0, then of seed 1, ...): a sweep stopped
    # early has all grid rows for its first seeds, not all seeds of its first rows.
    n_seeds = len(seed_list)
    todo = [specs[i * n_seeds + j] for j in range(n_seeds) for i in range(len(rows_of_grid))
            if specs[i * n_seeds + j].key not in done]
    keep = out_dir is not None and save_telemetry

    rows: List[Dict[str, Any]] = list(done.values())
    retried = 0   # runs of this call run again after their worker died
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(specs), initial=len(done), desc=f"sweep {_scenario_id(name)}", unit="run")
    try:
        for row, result in _iter_results(todo, executor, workers, keep):
            for k in setting_keys:
                if k in row:
                    row[k] = _columnable(row[k])
            if out_dir is not None:
                _write_row(out_dir, row, result)
            rows.append(row)
            retried += bool(row.get("retries"))
            if bar is not None:
                bar.update(1)
                bar.set_postfix(failed=sum(1 for r in rows if r.get("status") != "ok"),
                                **({"retried": retried} if retried else {}), refresh=False)
    finally:
        if bar is not None:
            bar.close()
    for row in rows:
        for k in setting_keys:
            row[k] = _columnable(row.get(k))
    table = _table(rows, setting_keys, order)
    if out_dir is not None:
        table.to_parquet(out_dir / RESULTS_FILE, index=False)
    table.attrs["executed"] = len(todo)
    table.attrs["skipped"] = len(done)
    # Saved runs found damaged and run again (also among executed), and runs run again after
    # their worker process died (a local pool's; Dask's scheduler does not tell).
    table.attrs["damaged"] = len(damaged)
    table.attrs["retried"] = retried
    return table


def robustness_table() -> pd.DataFrame:
    """The robustness sweep's table shipped with the package.

    Written by ``scripts/robustness_sweep.py`` (``data/robustness.parquet``); notebook
    ``09_robustness`` reads it.

    Returns
    -------
    pandas.DataFrame
        A table as :func:`sweep` returns it.

    Raises
    ------
    ImportError
        Without the ``sweep`` extra (pandas, pyarrow).
    """
    import io
    from importlib import resources

    import pandas as pd

    data = resources.files("snaphover").joinpath("data", "robustness.parquet").read_bytes()
    return pd.read_parquet(io.BytesIO(data))


#: The gust strength (W20, m/s) at which the robustness sweep compares vision configurations.
ROBUSTNESS_MODES_W20 = 2.5
#: The robustness sweep's vision configurations at ROBUSTNESS_MODES_W20, (i2a_mode, derotate) ->
#: label; the first is the scenarios' own.
ROBUSTNESS_CONFIGURATIONS = {
    ("accurate", True): "ours: accurate I2A, derotation",
    ("paper", True): "paper I2A, derotation",
    ("accurate", False): "accurate I2A, no derotation",
    ("paper", False): "paper's own: paper I2A, no derotation",
}
#: Per scenario, the estimate error the robustness summaries bound, and its bound (m): the 2D
#: snapshot position, the 3D height (:mod:`snaphover.acceptance`).
ROBUSTNESS_ESTIMATES = {"snapshot-2d": ("snapshot_position_rms_error", "SNAPSHOT_RMS_2D"),
                        "snapshot-3d": ("height_estimate_rms_error", "HEIGHT_RMS_3D")}


def _robustness_estimate(scenario: str) -> Tuple[str, float]:
    from . import acceptance

    metric, bound = ROBUSTNESS_ESTIMATES[scenario]
    return metric, float(getattr(acceptance, bound))


def robustness_levels(table: Optional[pd.DataFrame] = None) -> pd.DataFrame:
    """Per scenario and gust strength, what the robustness sweep's wind parts give.

    Parameters
    ----------
    table : pandas.DataFrame, optional
        Rows as :func:`robustness_table` returns them (default: that table); only the rows of
        the ``*-wind`` parts count.

    Returns
    -------
    pandas.DataFrame
        One row per (scenario, W20): the runs and how many completed; the hold (the largest
        distance from the snapshot point after the snapshot, cm: median, 90th percentile and
        worst); the fraction of runs that completed within 8 cm; the estimate error (cm: median
        and worst; the runs where it is missing) and the fraction of runs that completed within
        its bound (:data:`ROBUSTNESS_ESTIMATES`); the runs whose snapshot was lost at some frame.
    """
    import pandas as pd

    from . import acceptance

    if table is None:
        table = robustness_table()
    wind = table[table["part"].str.endswith("-wind")]
    rows = []
    for (scenario, w20), g in wind.groupby(["scenario", "wind.w20"]):
        estimate, bound = _robustness_estimate(str(scenario))
        hold, err = g["max_distance_from_snapshot"], g[estimate]
        ok = g["completed"]
        rows.append({"scenario": scenario, "W20 (m/s)": w20, "runs": len(g), "completed": int(ok.sum()),
                     "hold median (cm)": 100 * hold.median(), "hold p90 (cm)": 100 * hold.quantile(0.9),
                     "hold worst (cm)": 100 * hold.max(), "within 8 cm": float((ok & (hold < acceptance.HOLD)).mean()),
                     "estimate median (cm)": 100 * err.median(), "estimate worst (cm)": 100 * err.max(),
                     "estimate missing": int(err.isna().sum()),
                     "estimate within bound": float((ok & (err < bound)).mean()),
                     "snapshot lost (runs)": int((g["snapshot_lost_frames"] > 0).sum())})
    return pd.DataFrame(rows)


def robustness_mode_runs(table: pd.DataFrame, scenario: str) -> pd.DataFrame:
    """The rows of one scenario at :data:`ROBUSTNESS_MODES_W20` with a ``configuration`` column (the labels
    of :data:`ROBUSTNESS_CONFIGURATIONS`, in that order), on the seeds every configuration has."""
    import pandas as pd

    t = table[(table["scenario"] == scenario) & (table["wind.w20"] == ROBUSTNESS_MODES_W20)].copy()
    t["configuration"] = [ROBUSTNESS_CONFIGURATIONS[(m, bool(d))] for m, d in zip(t["i2a_mode"], t["derotate"])]
    seeds = set.intersection(*(set(g["seed"]) for _, g in t.groupby("configuration")))
    t = t[t["seed"].isin(seeds)]
    t["configuration"] = pd.Categorical(t["configuration"], categories=list(ROBUSTNESS_CONFIGURATIONS.values()))
    return t.sort_values(["configuration", "seed"])


def robustness_modes(table: Optional[pd.DataFrame] = None) -> pd.DataFrame:
    """Per scenario and vision configuration at :data:`ROBUSTNESS_MODES_W20`, what the robustness sweep gives.

    Parameters
    ----------
    table : pandas.DataFrame, optional
        Rows as :func:`robustness_table` returns them (default: that table).

    Returns
    -------
    pandas.DataFrame
        Indexed by configuration (:data:`ROBUSTNESS_CONFIGURATIONS`), one row per scenario that
        has a ``*-modes`` part and configuration, on the seeds every configuration has: the
        runs, how many completed, the hold (cm: median and worst), the estimate error (cm:
        median; the runs where it is missing) and the runs whose snapshot was lost.
    """
    import pandas as pd

    if table is None:
        table = robustness_table()
    out = []
    for scenario in ("snapshot-2d", "snapshot-3d"):
        if not (table["part"] == f"{scenario[-2:]}-modes").any():
            continue
        estimate, _ = _robustness_estimate(scenario)
        t = robustness_mode_runs(table, scenario)
        per = t.groupby("configuration", observed=True).agg(
            runs=("seed", "size"), completed=("completed", "sum"),
            hold_median_cm=("max_distance_from_snapshot", lambda v: 100 * v.median()),
            hold_worst_cm=("max_distance_from_snapshot", lambda v: 100 * v.max()),
            estimate_median_cm=(estimate, lambda v: 100 * v.median()),
            estimate_missing=(estimate, lambda v: int(v.isna().sum())),
            snapshot_lost_runs=("snapshot_lost_frames", lambda v: int((v > 0).sum())))
        per.insert(0, "scenario", scenario)
        out.append(per)
    if not out:
        return pd.DataFrame(columns=["scenario", "runs", "completed", "hold_median_cm", "hold_worst_cm",
                                     "estimate_median_cm", "estimate_missing", "snapshot_lost_runs"])
    return pd.concat(out)


# --- grid values written as text (``snaphover sweep --set KEY=V1,V2,...``) ------------------------
def parse_grid_values(text: str) -> List[Any]:
    """The values of one grid axis written as text, as ``snaphover sweep --set KEY=V1,V2,...`` takes it.

    Parameters
    ----------
    text : str
        A Python literal tuple gives its items (``0,2.5,5``; ``[1,0,0],[0,1,0]``), another
        literal one value (``5``, ``[1,0,0]``), and text that is no literal is split at
        commas (``paper,accurate``), each item parsed alone.

    Returns
    -------
    list
        The values.

    Examples
    --------
    >>> from snaphover.sweeps import parse_grid_values
    >>> parse_grid_values("0,2.5,5"), parse_grid_values("paper,accurate"), parse_grid_values("[1,0,0]")
    ([0, 2.5, 5], ['paper', 'accurate'], [[1, 0, 0]])
    """
    import ast

    from .settings import _parse_value

    try:
        value = ast.literal_eval(text)
    except (ValueError, SyntaxError):
        return [_parse_value(item.strip()) for item in text.split(",") if item.strip()]
    return list(value) if isinstance(value, tuple) else [value]
