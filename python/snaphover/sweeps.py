"""Monte Carlo and parameter sweeps: many closed-loop runs on local processes or a Dask cluster.

>>> import snaphover as sh
>>> table = sh.sweep("snapshot-2d", seeds=range(20), grid={"wind.w20": [0, 2.5, 5]},
...                  settings={"duration": 5.0})                          # doctest: +SKIP
>>> table.groupby("wind.w20")["max_distance_from_snapshot"].median()      # doctest: +SKIP

Each run is independent and deterministic per seed, so a sweep is a bag of tasks in the
``Client.map`` / ``as_completed`` shape of Dask. A task is a plain, picklable
:class:`RunSpec` (the scenario's name or factory, a dict of settings, a seed); the worker
builds the :class:`~snaphover.settings.Scenario` from it, runs it and returns one row (the
settings, the seed, every :meth:`SimResult.summary` metric, the status, the wall time, the
worker) and the telemetry. A run that raises becomes a row with ``status = "error"`` and the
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
  spare (:func:`render_overlap`; the telemetry is the same either way).
* ``executor="sequential"``: every run in this process, one after the other (debugging; the
  reference the other executors are tested against).
* ``executor=client``: a :class:`dask.distributed.Client`, e.g. ``Client("tcp://host:8786")``
  for a cluster started with ``dask scheduler`` / ``dask worker`` (SSH, Kubernetes, HPC job
  queues through ``dask-jobqueue``, cloud) or a ``LocalCluster``. The workers need snaphover
  installed; this machine only needs the scheduler's address.
* any :class:`concurrent.futures.Executor` (it gets ``submit`` calls).

With ``out=DIR`` each finished run leaves ``DIR/runs/<key>.json`` (its row) and, with
``save_telemetry``, ``DIR/runs/<key>.npz`` (:meth:`SimResult.save`), and the whole table is
written to ``DIR/results.parquet``. ``key`` is a hash of the scenario, the settings and the
seed (:func:`run_key`); a repeated call with the same ``out`` skips every run whose row is
already there (runs that raised are retried), so an interrupted sweep resumes where it stopped.

The extra ``snaphover[sweep]`` (dask[distributed], pandas, pyarrow) provides the table and the
cluster; ``import snaphover`` does not import them (they are imported here, when a sweep runs).
"""
from __future__ import annotations

import concurrent.futures
import dataclasses
import hashlib
import itertools
import json
import math
import multiprocessing
import os
import pathlib
import socket
import sys
import time
import traceback
from typing import (
    TYPE_CHECKING,
    Any,
    Callable,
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

__all__ = ["sweep", "RunSpec", "run_key", "run_spec", "expand_grid", "parse_seeds", "setting_columns",
           "check_out_dir", "local_pool", "SWEEP_COLUMNS", "RESULTS_FILE"]

#: The table's file inside ``out``.
RESULTS_FILE = "results.parquet"
#: Columns every row has besides its settings and metrics.
SWEEP_COLUMNS = ("scenario", "seed", "status", "completed", "error", "wall_time", "worker", "key")
# Summary entries that are not metrics (they are columns of their own).
_NOT_METRICS = ("scenario", "status", "seed")

ScenarioRef = Union[str, Callable[..., "Scenario"]]


@dataclasses.dataclass(frozen=True)
class RunSpec:
    """One run of a sweep, as plain data (picklable, hashable by :attr:`key`).

    scenario: a scenario name of :data:`snaphover.scenarios.SCENARIOS` or a picklable factory
    (a module-level function ``f(seed=..., overrides=...) -> Scenario``); settings: dotted keys
    for :meth:`Scenario.set`; seed: the run's seed."""

    scenario: ScenarioRef
    settings: Tuple[Tuple[str, Any], ...]
    seed: int
    key: str

    def build(self) -> Scenario:
        """The :class:`~snaphover.settings.Scenario` of this run."""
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
    """The run's identity: the first 16 hex digits of SHA-256 over the scenario, the settings
    (sorted by key, values as JSON) and the seed. Equal runs have equal keys in every process."""
    text = json.dumps({"scenario": _scenario_id(scenario), "settings": _canonical(dict(settings)),
                       "seed": int(seed)}, sort_keys=True, allow_nan=True, default=repr)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def run_spec(scenario: ScenarioRef, settings: Mapping[str, Any], seed: int) -> RunSpec:
    """A :class:`RunSpec` with its :func:`run_key`."""
    from .settings import check_seed

    seed = check_seed(seed)
    settings = {str(k): _canonical(v) for k, v in settings.items()}
    return RunSpec(scenario, tuple(sorted(settings.items())), seed, run_key(scenario, settings, seed))


def expand_grid(grid: Union[None, Mapping[str, Sequence[Any]], Sequence[Mapping[str, Any]]]) -> List[Dict[str, Any]]:
    """The grid's rows: a mapping of key -> values gives the full product (in key order, the last
    key fastest); a sequence of mappings is taken as the explicit rows; None is one empty row."""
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
    """Seeds from an int ``n`` (0..n-1), a ``"start:stop"`` range text or ``"1,5,9"``, or an
    iterable of ints; each checked by :func:`~snaphover.settings.check_seed`, no duplicates."""
    from .settings import check_seed

    if isinstance(seeds, bool):
        raise ValueError(f"seeds must be a count, a range or a list of integers, got {seeds!r}")
    if isinstance(seeds, int):
        if seeds < 1:
            raise ValueError(f"a seed count must be at least 1, got {seeds}")
        out = list(range(seeds))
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
    else:
        out = list(seeds)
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
    """Run one :class:`RunSpec`: ``(row, result)``; ``result`` is the :class:`SimResult` if
    ``keep_telemetry`` (else None). Any exception becomes the row's ``error``."""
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
    """llvmpipe rasteriser threads for one of ``workers`` processes on ``cpus`` CPUs: its share,
    at least 1."""
    cpus = cpus or os.cpu_count() or 1
    return max(1, cpus // max(1, workers))


#: In a sweep worker: whether its runs render ahead on a second thread (None: as each run's
#: settings say). Set by the pool's initializer from the worker's share of the CPUs.
_WORKER_RENDER_OVERLAP: Optional[bool] = None


def render_overlap(workers: int, cpus: Optional[int] = None) -> bool:
    """Whether each of ``workers`` processes on ``cpus`` CPUs should overlap its runs' rendering
    with their vision. A run that overlaps keeps about 1.5 CPUs busy, so with a CPU or more to
    spare per worker it is the faster order; with one CPU per worker or less the second thread
    only competes with the other workers, and rendering in turn (serial) gives the most runs per
    minute (benchmarks/sweep.py measures both)."""
    cpus = cpus or os.cpu_count() or 1
    return cpus >= 2 * max(1, workers)


def _init_worker(lp_threads: int, overlap: Optional[bool] = None) -> None:
    global _WORKER_RENDER_OVERLAP
    # Read by Mesa when the process creates its first GL context (none exists yet in a fresh
    # spawned worker); an explicit user setting wins.
    os.environ.setdefault("LP_NUM_THREADS", str(lp_threads))
    _WORKER_RENDER_OVERLAP = overlap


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
        executor.run(_dask_worker_setup, per_host)
        # pure=False: two runs are never merged by Dask's key (our resume has its own keys).
        futures = executor.map(execute, list(specs), keep_telemetry=keep, pure=False)
        for future in as_completed(futures):
            yield future.result()
            future.release()
        return
    if executor is None:
        with local_pool(min(workers or os.cpu_count() or 1, len(specs))) as pool:
            yield from _drain(pool, specs, keep)
        return
    if isinstance(executor, concurrent.futures.Executor):
        yield from _drain(executor, specs, keep)
        return
    raise ValueError("executor must be None (local processes), 'sequential', a dask.distributed.Client or a "
                     f"concurrent.futures.Executor, got {type(executor).__name__}")


def local_pool(workers: Optional[int] = None, overlap: Optional[bool] = None) -> concurrent.futures.ProcessPoolExecutor:
    """The local executor of :func:`sweep`: ``workers`` (default one per CPU) processes started
    by ``spawn``, each with ``LP_NUM_THREADS`` set to its share of the CPUs before its first GL
    context. ``overlap``: whether the workers' runs render ahead on a second thread (default:
    :func:`render_overlap` of the worker count; a run's own ``overlap_render`` setting wins).
    Reuse one for many sweeps (``executor=pool``) to start the processes once."""
    n = workers or os.cpu_count() or 1
    if n < 1:
        raise ValueError(f"workers must be at least 1, got {n}")
    if overlap is None:
        overlap = render_overlap(n)
    return concurrent.futures.ProcessPoolExecutor(max_workers=n, mp_context=multiprocessing.get_context("spawn"),
                                                  initializer=_init_worker, initargs=(llvmpipe_threads(n), overlap))


def _drain(pool: concurrent.futures.Executor, specs: Sequence[RunSpec],
           keep: bool) -> Iterator[Tuple[Dict[str, Any], Any]]:
    futures = {pool.submit(execute, spec, keep): spec for spec in specs}
    try:
        for future in concurrent.futures.as_completed(futures):
            try:
                yield future.result()
            except Exception as exc:  # noqa: BLE001 - e.g. a worker process that died: the run's row says so
                spec = futures[future]
                yield ({"scenario": _scenario_id(spec.scenario), "seed": spec.seed, "key": spec.key,
                        **dict(spec.settings), "status": "error", "completed": False,
                        "error": f"{type(exc).__name__}: {exc}", "wall_time": math.nan, "worker": ""}, None)
    finally:
        for future in futures:
            future.cancel()


def _check_config(config: _core.ClosedLoopConfig) -> None:
    import copy

    import numpy as np

    config = copy.copy(config)
    if config.texture.size == 0:   # the shipped texture is loaded by the worker; any stands in here
        config.texture = np.zeros((2, 2), np.uint8)
    config.validate()


def check_out_dir(out: pathlib.Path) -> None:
    """ValueError unless ``out`` is new, empty, or a sweep's directory (it has ``runs/`` or
    ``results.parquet``): a sweep adds to its own directory, never into someone else's files."""
    if not out.exists():
        return
    if not out.is_dir():
        raise ValueError(f"out={str(out)!r} exists and is not a directory")
    if any(out.iterdir()) and not (_runs_dir(out).is_dir() or (out / RESULTS_FILE).is_file()):
        raise ValueError(f"out={str(out)!r} is a non-empty directory that is not a sweep's (no runs/ or "
                         f"{RESULTS_FILE}); choose a new or empty directory")


def setting_columns(table: pd.DataFrame) -> List[str]:
    """The setting columns of a sweep table (those between ``scenario`` and ``seed``)."""
    columns = list(table.columns)
    if "scenario" not in columns or "seed" not in columns:
        raise ValueError("not a sweep table: it has no 'scenario' and 'seed' columns")
    return columns[columns.index("scenario") + 1: columns.index("seed")]


def _runs_dir(out: pathlib.Path) -> pathlib.Path:
    return out / "runs"


def _load_done(out: pathlib.Path) -> Dict[str, Dict[str, Any]]:
    """Rows already in ``out`` (runs that raised are not 'done': they are retried)."""
    done = {}
    runs = _runs_dir(out)
    if runs.is_dir():
        for path in sorted(runs.glob("*.json")):
            try:
                row = json.loads(path.read_text(encoding="utf-8"))
            except (OSError, json.JSONDecodeError):
                continue   # a row cut short by an interrupted write: run it again
            if row.get("status") != "error":
                done[path.stem] = row
    return done


def _write_row(out: pathlib.Path, row: Mapping[str, Any], result: Any) -> None:
    from .results import dumps_json

    runs = _runs_dir(out)
    runs.mkdir(parents=True, exist_ok=True)
    if result is not None:
        result.save(runs / f"{row['key']}.npz")
    tmp = runs / f".{row['key']}.json.tmp"
    tmp.write_text(dumps_json(row), encoding="utf-8")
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
    metrics = [c for c in frame.columns if c not in SWEEP_COLUMNS and c not in setting_keys and c != "traceback"]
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
    """Run ``scenario`` for every grid row and seed; returns a pandas DataFrame, one row per run.

    Parameters
    ----------
    scenario:
        a scenario name (``"snapshot-2d"``), a module-level factory ``f(seed=, overrides=)``, or a
        :class:`~snaphover.settings.Scenario` of the library (sent as its name plus the settings
        in which it differs).
    seeds:
        a count ``n`` (seeds 0..n-1), ``"start:stop"``, or a list of seeds.
    grid:
        ``{"wind.w20": [0, 2.5, 5], "resolution": [200, 400]}`` (the full product) or a list of
        dicts (explicit rows); any key :meth:`Scenario.set` takes.
    settings:
        settings applied to every run (under the grid's), e.g. ``{"duration": 5.0}``.
    executor, workers:
        None (a local process pool of ``workers`` processes, default one per CPU), ``"sequential"``,
        a :class:`dask.distributed.Client`, or a :class:`concurrent.futures.Executor`.
    out:
        a directory: rows and telemetry per run under ``out/runs/``, the table as
        ``out/results.parquet``; runs already there are skipped (resume).
    save_telemetry:
        with ``out``, also save each run's :class:`SimResult` (``out/runs/<key>.npz``, ~2.5 MB
        for 10 s).
    progress:
        a tqdm bar over the runs.

    Columns: ``scenario``, the settings (grid and ``settings`` keys), ``seed``, every
    :meth:`SimResult.summary` metric (NaN where missing, and for a run that raised),
    ``status`` (``"ok"``, the simulator's reason for stopping, or ``"error"``), ``completed``
    (status is ``"ok"``), ``error`` (the exception, empty if none), ``wall_time`` (s, in the
    worker), ``worker``, ``key`` (:func:`run_key`). Rows are in grid order, then seed order;
    the runs are submitted seed by seed, so an interrupted sweep has covered the whole grid
    for its first seeds.
    """
    import pandas as pd  # noqa: F401 - fail here, before any run, if the extra is missing

    name, base = _scenario_source(scenario)
    fixed = {**base, **dict(settings or {})}
    rows_of_grid = expand_grid(grid)
    seed_list = parse_seeds(seeds)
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
    if out_dir is not None:
        check_out_dir(out_dir)
        out_dir.mkdir(parents=True, exist_ok=True)
        done = {k: v for k, v in _load_done(out_dir).items() if k in set(order)}
    # Submitted seed by seed (every grid row of seed 0, then of seed 1, ...): a sweep stopped
    # early has all grid rows for its first seeds, not all seeds of its first rows.
    n_seeds = len(seed_list)
    todo = [specs[i * n_seeds + j] for j in range(n_seeds) for i in range(len(rows_of_grid))
            if specs[i * n_seeds + j].key not in done]
    keep = out_dir is not None and save_telemetry

    rows: List[Dict[str, Any]] = list(done.values())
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
            if bar is not None:
                bar.update(1)
                bar.set_postfix(failed=sum(1 for r in rows if r.get("status") != "ok"), refresh=False)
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
    return table


def robustness_table() -> pd.DataFrame:
    """The robustness sweep's table shipped with the package (``data/robustness.parquet``,
    written by ``scripts/robustness_sweep.py``; ``notebooks/09_robustness.ipynb``)."""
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
    """The values of one ``--set KEY=V1,V2,...``: a Python literal tuple gives its items
    (``0,2.5,5``; ``[1,0,0],[0,1,0]``), another literal one value (``5``, ``[1,0,0]``), and
    text that is no literal is split at commas (``paper,accurate``), each item parsed alone."""
    import ast

    from .settings import _parse_value

    try:
        value = ast.literal_eval(text)
    except (ValueError, SyntaxError):
        return [_parse_value(item.strip()) for item in text.split(",") if item.strip()]
    return list(value) if isinstance(value, tuple) else [value]
