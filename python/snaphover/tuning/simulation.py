"""Tuning on the vision-in-the-loop simulation: Nelder-Mead over any settings, each candidate
scored by a sweep over the same seeds.

>>> from snaphover import tuning
>>> result = tuning.tune_scenario("snapshot-2d", parameters=[("controller.x.kp", "controller.y.kp")],
...                               seeds=range(8), held_out_seeds=range(8, 16),
...                               objective="max_distance_from_snapshot")     # doctest: +SKIP
>>> result.best_settings, result.held_out                                    # doctest: +SKIP

The linear-model tuning (:func:`~snaphover.tuning.tune_itae`) sees neither the camera, the
vision errors, the gusts nor the limits; this one flies the whole closed loop (rendering, I2A,
estimators, the nonlinear helicopter) and scores what the scenario is for. Every evaluation
runs the same seeds (common random numbers: the difference between two candidates is not
drowned by the gusts' seed-to-seed spread), through :func:`snaphover.sweep` on the chosen
executor (a local pool kept for the whole search, or a Dask client). The held-out seeds are
flown only by the start and the best candidate, to show the improvement is not a fit to the
tuning seeds' particular gusts.

Scoring: ``objective`` is a metric of :meth:`snaphover.SimResult.summary` (the mean over the seeds is
minimised) or a callable taking the evaluation's sweep table and returning a number. A run
that did not complete, or whose metric is missing (NaN: an estimate lost), makes the candidate
cost ``failure_cost`` plus its mean over the runs that have it, so the search is pushed back to
where every run flies, never rewarded for a lost estimate.
"""
from __future__ import annotations

import dataclasses
import time
from typing import TYPE_CHECKING, Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

if TYPE_CHECKING:  # pandas is the sweep extra's; the settings are imported where used
    import pandas as pd

    from ..settings import Scenario

__all__ = ["tune_scenario", "ScenarioTuningResult", "FAILURE_COST"]

#: Added to the objective of a candidate with a run that did not complete or a missing metric.
FAILURE_COST = 1.0e3

#: A tuned parameter: a dotted key, or a tuple of keys that share one value.
Parameter = Union[str, Sequence[str]]


@dataclasses.dataclass
class ScenarioTuningResult:
    """Outcome of :func:`~snaphover.tuning.simulation.tune_scenario`: the start and best
    settings, their scores on the tuning and held-out seeds, and every evaluation."""

    scenario: str
    parameters: List[Tuple[str, ...]]  #: the tuned settings; a tuple of keys shares one value
    initial_settings: Dict[str, float]  #: every key of ``parameters`` at the start
    best_settings: Dict[str, float]  #: ... at the best candidate found
    initial_score: float  #: objective on the tuning seeds at the start
    best_score: float  #: ... at the best candidate
    held_out_seeds: List[int]
    held_out: Dict[str, float]  #: {"initial": score, "best": score} on the held-out seeds (empty if none)
    history: Any  #: pandas DataFrame: one row per evaluation (the values, the score, runs completed)
    tables: Dict[str, Any]  #: sweep tables: "initial", "best" (tuning seeds), "held_out_initial", "held_out_best"
    evaluations: int
    elapsed: float  #: s of wall time
    message: str

    @property
    def improved(self) -> bool:
        """The best candidate scores better than the start on the held-out seeds (on the tuning
        seeds if there are none)."""
        if self.held_out:
            return self.held_out["best"] < self.held_out["initial"]
        return self.best_score < self.initial_score


def _keys(parameter: Parameter) -> Tuple[str, ...]:
    keys = (parameter,) if isinstance(parameter, str) else tuple(parameter)
    if not keys or not all(isinstance(k, str) and k for k in keys):
        raise ValueError(f"a parameter is a dotted key or a tuple of dotted keys, got {parameter!r}")
    return keys


def _current_value(scenario: Scenario, key: str) -> float:
    target: Any = scenario.config
    path = key.replace("__", ".").split(".")
    for part in path:
        if not hasattr(target, part):
            raise ValueError(f"unknown setting {key!r}")
        target = getattr(target, part)
    if isinstance(target, bool) or not isinstance(target, (int, float)):
        raise ValueError(f"{key} is not a number ({target!r}); only numeric settings can be tuned")
    return float(target)


def score_table(table: pd.DataFrame, objective: Union[str, Callable[[Any], float]],
                failure_cost: float = FAILURE_COST) -> float:
    """The score of one evaluation's sweep table (see the module docstring).

    Parameters
    ----------
    table : pandas.DataFrame
        A sweep table (:func:`snaphover.sweep`).
    objective : str or callable
        A metric column (its mean over the runs that have it) or ``f(table) -> float``.
    failure_cost : float, default 1000
        Added when a run did not complete or misses the metric.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        For a metric not in the table.
    """
    if callable(objective):
        return float(objective(table))
    if objective not in table:
        raise ValueError(f"no metric {objective!r} in the sweep table")
    values = np.asarray(table[objective], dtype=float)
    finite = np.isfinite(values)
    failed = (~table["completed"].to_numpy(bool)) | ~finite
    mean = float(np.mean(values[finite])) if finite.any() else 0.0
    return mean + (failure_cost if failed.any() else 0.0)


def tune_scenario(scenario: Any, parameters: Sequence[Union[str, Sequence[str]]], seeds: Any = 8,
                  objective: Union[str, Callable[[Any], float]] = "max_distance_from_snapshot", *,
                  executor: Any = None,
                  workers: Optional[int] = None, held_out_seeds: Any = None,
                  settings: Optional[Mapping[str, Any]] = None, x0: Optional[Sequence[float]] = None,
                  max_evaluations: int = 40, initial_step: float = 0.2, log_scale: Optional[bool] = None,
                  failure_cost: float = FAILURE_COST, progress: bool = True) -> ScenarioTuningResult:
    """Minimise ``objective`` of ``scenario`` over ``parameters`` with Nelder-Mead.

    Needs the sweep extra (pandas, dask). Every evaluation is a sweep over the same seeds.

    Parameters
    ----------
    scenario : str or callable or snaphover.Scenario
        A scenario name, factory or library Scenario (as for :func:`snaphover.sweep`).
    parameters : sequence of str or tuple of str
        Dotted keys of numeric settings (``"controller.x.kp"``); a tuple of keys tunes one
        value shared by all of them (``("controller.x.kp", "controller.y.kp")``).
    seeds : int or iterable of int, default 8
        The seeds of every evaluation (an int n: 0 .. n - 1).
    objective : str or callable, default "max_distance_from_snapshot"
        A summary metric (its mean over the seeds is minimised) or ``f(table) -> float``.
    executor : optional
        As for :func:`snaphover.sweep`; None starts one local pool for the whole search.
    workers : int, optional
        The local pool's processes.
    held_out_seeds : int or iterable of int, optional
        Seeds flown by the start and the best candidate only (disjoint from ``seeds``).
    settings : dict, optional
        Fixed settings of every run (e.g. ``{"duration": 6.0}``).
    x0 : sequence of float, optional
        The starting values (default: the scenario's, the first key of each parameter).
    max_evaluations : int, default 40
        The budget of candidates, >= 2 (each one sweep over ``seeds``).
    initial_step : float, default 0.2
        The initial simplex's relative size (0.2: each vertex moves one parameter by 20 %).
    log_scale : bool, optional
        Search the logarithms (default: if every start value is > 0, as for gains); the
        parameters then stay positive.
    failure_cost : float, default 1000
        Added to a candidate with a run that did not complete or a missing metric.
    progress : bool, default True
        Show a tqdm bar.

    Returns
    -------
    ScenarioTuningResult

    Raises
    ------
    ValueError
        For no parameters, a setting in two parameters, an unknown or non-numeric setting,
        overlapping seeds, or a bad ``x0`` or budget.
    """
    import pandas as pd

    from .. import sweeps

    if max_evaluations < 2:
        raise ValueError(f"max_evaluations must be at least 2, got {max_evaluations}")
    name, base = sweeps._scenario_source(scenario)
    fixed = {**base, **dict(settings or {})}
    params = [_keys(p) for p in parameters]
    if not params:
        raise ValueError("no parameters to tune")
    flat = [k for keys in params for k in keys]
    if len(set(flat)) != len(flat):
        raise ValueError("a setting appears in two parameters")
    probe = sweeps.RunSpec(name, tuple(sorted(fixed.items())), 0, "").build()
    start = np.array([_current_value(probe, keys[0]) for keys in params] if x0 is None else x0, dtype=float)
    if start.shape != (len(params),) or not np.isfinite(start).all():
        raise ValueError(f"x0 must be {len(params)} finite numbers, got {x0!r}")
    log = bool(np.all(start > 0)) if log_scale is None else bool(log_scale)
    if log and np.any(start <= 0):
        raise ValueError("log_scale needs positive start values")
    seed_list = sweeps.parse_seeds(seeds)
    held = sweeps.parse_seeds(held_out_seeds) if held_out_seeds is not None else []
    if set(held) & set(seed_list):
        raise ValueError("held_out_seeds overlap the tuning seeds")

    def values_of(z: np.ndarray) -> np.ndarray:
        return np.exp(z) if log else z

    def settings_of(values: np.ndarray) -> Dict[str, float]:
        return {k: float(v) for keys, v in zip(params, values) for k in keys}

    pool = None
    run_on = executor
    if executor is None:
        pool = sweeps.local_pool(workers)
        run_on = pool
    history: List[Dict[str, Any]] = []
    cache: Dict[Tuple[float, ...], Tuple[float, Any, np.ndarray]] = {}
    started = time.perf_counter()
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=max_evaluations, desc=f"tune {sweeps._scenario_id(name)}", unit="eval")

    def evaluate(values: np.ndarray, run_seeds: List[int], record: bool = True) -> Tuple[float, Any]:
        table = sweeps.sweep(name, seeds=run_seeds, grid=[settings_of(values)], settings=fixed,
                             executor=run_on, progress=False)
        score = score_table(table, objective, failure_cost)
        if record:
            history.append({"evaluation": len(history), **settings_of(values), "score": score,
                            "completed": float(table["completed"].mean())})
            if bar is not None:
                bar.update(1)
                bar.set_postfix(best=min(h["score"] for h in history), refresh=False)
        return score, table

    class _Budget(Exception):
        pass

    def cost(z: np.ndarray) -> float:
        z = np.asarray(z, dtype=float)
        key = tuple(z)   # (Nelder-Mead revisits vertices: each candidate is flown once)
        if key not in cache:
            if len(history) >= max_evaluations:
                raise _Budget
            values = values_of(z)
            cache[key] = (*evaluate(values, seed_list), values)
        return cache[key][0]

    import scipy.optimize

    z0 = np.log(start) if log else start.copy()
    step = np.log1p(initial_step) if log else initial_step * np.where(start != 0, np.abs(start), 1.0)
    simplex = np.vstack([z0] + [z0 + step * np.eye(len(z0))[i] for i in range(len(z0))])
    message = ""
    try:
        try:
            res = scipy.optimize.minimize(cost, z0, method="Nelder-Mead",
                                          options={"initial_simplex": simplex, "maxfev": max_evaluations,
                                                   "xatol": 1e-3, "fatol": 1e-6})
            message = str(res.message)
        except _Budget:
            message = f"stopped at the budget of {max_evaluations} evaluations"
        best_key = min(cache, key=lambda k: cache[k][0])
        initial_score, initial_table, _ = cache[tuple(z0)]
        best_score, best_table, best_values = cache[best_key]
        held_scores: Dict[str, float] = {}
        tables = {"initial": initial_table, "best": best_table}
        if held:
            held_scores["initial"], tables["held_out_initial"] = evaluate(values_of(z0), held, record=False)
            held_scores["best"], tables["held_out_best"] = evaluate(best_values, held, record=False)
    finally:
        if bar is not None:
            bar.close()
        if pool is not None:
            pool.shutdown(cancel_futures=True)
    return ScenarioTuningResult(
        scenario=sweeps._scenario_id(name), parameters=params,
        initial_settings=settings_of(values_of(z0)), best_settings=settings_of(best_values),
        initial_score=initial_score, best_score=best_score, held_out_seeds=held, held_out=held_scores,
        history=pd.DataFrame(history), tables=tables, evaluations=len(history),
        elapsed=time.perf_counter() - started, message=message)
