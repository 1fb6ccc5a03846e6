"""tune_scenario: Nelder-Mead on the vision-in-the-loop simulation, each
candidate a sweep over the same seeds."""
from __future__ import annotations

import math

import pytest

import snaphover as sh
from snaphover import tuning

pd = pytest.importorskip("pandas")

# A short hold from rest in gusts: the snapshot at 0.1 s, then 1.4 s of position hold.
HOLD = {"duration": 1.5, "initial_velocity_ned": [0.0, 0.0, 0.0], "snapshot_time": 0.1, "wind.w20": 5.0}
KP = ("controller.x.kp", "controller.y.kp")
KD = ("controller.x.kd", "controller.y.kd")
DETUNED_KD = 0.05   # the scenario's (linear-model) velocity gain is 0.34 (m/s -> rad of tilt)


@pytest.fixture(scope="module")
def tuned():
    return tuning.tune_scenario("snapshot-2d", parameters=[KD], seeds=[0, 1], held_out_seeds=[2], x0=[DETUNED_KD],
                                settings=HOLD, objective="max_distance_from_snapshot", max_evaluations=5,
                                executor="sequential", progress=False)


def test_tuner_improves_a_detuned_hold(tuned):
    # Catches candidates not reaching the runs (every score equal), a search that does not move
    # or moves the wrong way, and a result that is not the best candidate flown. Independent
    # expectation: with a seventh of the velocity damping (kd 0.05) the gusts push the vehicle
    # further from the snapshot point, so the search must raise kd, and the improvement holds
    # on a seed it never saw.
    r = tuned
    h = r.history
    assert len(h) == r.evaluations == 5 and (h["completed"] == 1.0).all()
    assert h.loc[0, "controller.x.kd"] == pytest.approx(DETUNED_KD) and h.loc[0, "score"] == r.initial_score
    assert h["score"].nunique() == 5
    assert r.best_score == h["score"].min() < r.initial_score
    assert r.best_settings["controller.x.kd"] == r.best_settings["controller.y.kd"] > DETUNED_KD
    assert r.held_out["best"] < r.held_out["initial"] and r.improved
    # The best settings flown again give the best score (each evaluation is a plain sweep).
    again = sh.sweep("snapshot-2d", seeds=[0, 1], grid=[r.best_settings], settings=HOLD, executor="sequential",
                     progress=False)
    assert again["max_distance_from_snapshot"].mean() == r.best_score
    assert list(r.tables["held_out_best"]["seed"]) == [2]


def test_score_counts_failed_runs_and_missing_metrics_as_failures():
    # Catches a candidate rewarded for a lost estimate (NaN dropped from the mean) or a crash.
    table = pd.DataFrame({"m": [0.1, 0.3, math.nan], "completed": [True, True, True]})
    assert tuning.score_table(table, "m") == pytest.approx(0.2 + tuning.simulation.FAILURE_COST)
    table = pd.DataFrame({"m": [0.1, 0.3], "completed": [True, False]})
    assert tuning.score_table(table, "m") == pytest.approx(0.2 + tuning.simulation.FAILURE_COST)
    table = pd.DataFrame({"m": [0.1, 0.3], "completed": [True, True]})
    assert tuning.score_table(table, "m") == pytest.approx(0.2)
    assert tuning.score_table(table, lambda t: t["m"].max()) == 0.3
    with pytest.raises(ValueError, match="no metric"):
        tuning.score_table(table, "other")


@pytest.mark.parametrize("kwargs, match", [
    ({"parameters": ["controller.x.nope"]}, "unknown setting"),
    ({"parameters": ["derotate"]}, "not a number"),
    ({"parameters": [KP, "controller.x.kp"]}, "two parameters"),
    ({"parameters": [KP], "held_out_seeds": [0]}, "overlap"),
    ({"parameters": [KP], "max_evaluations": 1}, "at least 2"),
    ({"parameters": [KP], "x0": [1.0, 2.0]}, "x0"),
])
def test_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        tuning.tune_scenario("snapshot-2d", seeds=[0], settings=HOLD, executor="sequential", progress=False,
                             **kwargs)
