"""sh.sweep: one row per run on every executor, failed runs as rows, resume, the CLI."""
from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

import snaphover as sh
from snaphover import cli, sweeps

pd = pytest.importorskip("pandas")

# Short runs with a snapshot (at 0.4 s of 0.8 s) so that the hold and estimate metrics exist.
SHORT = {"duration": 0.8, "snapshot_time": 0.4}
GRID = {"wind.w20": [2.5, 5.0]}  # (in calm air the seed changes nothing)
VOLATILE = ("wall_time", "worker")


def _metrics(table):
    return table[[c for c in table.columns if c not in VOLATILE]]


@pytest.fixture(scope="module")
def sequential():
    return sh.sweep("snapshot-2d", seeds=2, grid=GRID, settings=SHORT, executor="sequential", progress=False)


def test_import_snaphover_does_not_import_the_sweep_extra():
    # Catches a top-level `import pandas` / `import dask` slipping into the package (the extra
    # is optional: plain `import snaphover` must work without it).
    code = ("import sys, snaphover; snaphover.sweep; "
            "print([m for m in ('pandas', 'dask', 'distributed', 'pyarrow') if m in sys.modules])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_rows_columns_and_order(sequential):
    t = sequential
    assert len(t) == 4 and list(t["wind.w20"]) == [2.5, 2.5, 5.0, 5.0] and list(t["seed"]) == [0, 1, 0, 1]
    assert list(t.columns[:4]) == ["scenario", "duration", "snapshot_time", "wind.w20"]
    assert t["completed"].all() and (t["status"] == "ok").all() and (t["error"] == "").all()
    # Every summary() metric is a column; the settings keep their names (the summary's own
    # `duration`, the time of the last frame, becomes summary.duration; snapshot_time alike).
    one = sh.scenarios.get("snapshot-2d", seed=1, overrides={**SHORT, "wind.w20": 5.0}).run().summary()
    row = t.iloc[3]
    for key, value in one.items():
        if key in ("scenario", "status", "seed"):
            continue
        column = f"summary.{key}" if key in ("duration", "snapshot_time") else key
        # (independent check: a run made here, by hand, gives the row's numbers bit for bit)
        assert (math.isnan(value) and math.isnan(row[column])) or row[column] == value, key
    assert row["duration"] == 0.8 and row["snapshot_time"] == 0.4
    # The runs really differ (so equal tables below are not equal by accident).
    assert len(set(t["max_distance_from_snapshot"])) == 4
    assert np.isfinite(t["snapshot_position_rms_error"]).all()
    assert len(set(t["key"])) == 4 and (t["wall_time"] > 0).all()


def test_local_processes_and_dask_cluster_give_the_sequential_table(sequential):
    # Catches settings or seeds lost on the way to a worker (pickling of the run spec), a
    # worker-dependent result (e.g. the llvmpipe thread count changing the image), and rows
    # put out of order by as_completed.
    pool = sh.sweep("snapshot-2d", seeds=2, grid=GRID, settings=SHORT, workers=2, progress=False)
    pd.testing.assert_frame_equal(_metrics(pool), _metrics(sequential))
    # Every run went to a worker process, not this one. (Which of the two workers takes which
    # run is the pool's choice: one may take all four while the other is still starting.)
    parent = sequential["worker"].iloc[0]
    assert (pool["worker"] != parent).all() and pool["worker"].nunique() <= 2

    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        dask_table = sh.sweep("snapshot-2d", seeds=2, grid=GRID, settings=SHORT, executor=client, progress=False)
    pd.testing.assert_frame_equal(_metrics(dask_table), _metrics(sequential))
    assert all(w.startswith("tcp://127.0.0.1:") for w in dask_table["worker"])


def test_workers_render_in_turn_when_they_have_no_cpu_to_spare():
    # A run that overlaps keeps ~1.5 CPUs busy: the overlap pays only with 2 CPUs per worker.
    # (That the order changes no metric is the test above: 2 workers on this machine's 2 CPUs
    # run serial, the sequential reference overlapped.)
    from snaphover.sweeps import render_overlap

    assert render_overlap(1, cpus=2) and render_overlap(2, cpus=4) and render_overlap(1, cpus=1) is False
    assert not render_overlap(2, cpus=2) and not render_overlap(3, cpus=4) and not render_overlap(8, cpus=2)


def test_a_runs_own_overlap_render_wins_over_the_workers_choice(monkeypatch):
    # Catches the worker's render order overriding the run's setting (settings are pairs).
    seen = []
    run = sh.Scenario.run

    def recording_run(self, *args, **kwargs):
        seen.append(self.config.overlap_render)
        return run(self, *args, **kwargs)

    monkeypatch.setattr(sh.Scenario, "run", recording_run)
    monkeypatch.setattr(sweeps, "_WORKER_RENDER_OVERLAP", False)
    for own in (True, None):
        settings = {"duration": 0.1} | ({} if own is None else {"overlap_render": own})
        row, _ = sweeps.execute(sweeps.run_spec("snapshot-2d", settings, seed=0))
        assert row["status"] == "ok", row
    assert seen == [True, False]


_COUNT_FILE = None


def raising_factory(seed=0, overrides=None):
    """A scenario factory that fails for seed 1 and counts its calls in a file."""
    if _COUNT_FILE is not None:
        with open(_COUNT_FILE, "a") as f:
            f.write(f"{seed}\n")
    if seed == 1:
        raise RuntimeError("seed 1 is broken on purpose")
    return sh.scenarios.snapshot_2d(seed=seed, overrides=overrides)


def test_a_failing_run_becomes_a_row_and_the_sweep_goes_on():
    # Catches an exception in one run aborting the sweep or dropping its row; and a run that
    # diverges (max_distance of 5 cm: the vehicle starts at 2 m/s) reported as an error or
    # as a completed run.
    t = sh.sweep(raising_factory, seeds=3, grid={"max_distance": [100.0, 0.05]}, settings={"duration": 0.6},
                 executor="sequential", progress=False)
    assert len(t) == 6
    broken = t[t["seed"] == 1]
    assert (broken["status"] == "error").all() and not broken["completed"].any()
    assert broken["error"].str.contains("RuntimeError: seed 1 is broken on purpose").all()
    assert broken["max_distance_from_snapshot"].isna().all() and broken["height_range"].isna().all()
    fine = t[(t["seed"] != 1) & (t["max_distance"] == 100.0)]
    assert fine["completed"].all() and (fine["error"] == "").all()
    stopped = t[(t["seed"] != 1) & (t["max_distance"] == 0.05)]
    assert not stopped["completed"].any() and (stopped["error"] == "").all()
    assert stopped["status"].str.startswith("fly-away at t = 0.02").all(), list(stopped["status"])
    assert (stopped["frames"] < 30).all()


def test_bad_settings_fail_before_any_run(tmp_path):
    # Catches a misspelt key or an out-of-range value burning a whole sweep as error rows.
    with pytest.raises(ValueError, match="unknown setting 'wind.gust'"):
        sh.sweep("snapshot-2d", seeds=2, grid={"wind.gust": [1, 2]}, executor="sequential", progress=False)
    with pytest.raises(ValueError, match=r"velocity_filter.gain must be in \[0, 1\], got 2"):
        sh.sweep("snapshot-2d", seeds=2, grid={"velocity_filter.gain": [0.1, 2]}, executor="sequential",
                 progress=False)
    with pytest.raises(ValueError, match="duplicate"):
        sh.sweep("snapshot-2d", seeds=1, grid=[{"w20": 1}, {"w20": 1}], executor="sequential", progress=False)
    # A directory with someone else's files is not a sweep's: refused, nothing written.
    (tmp_path / "notes.txt").write_text("mine")
    with pytest.raises(ValueError, match="not a sweep"):
        sh.sweep("snapshot-2d", seeds=1, settings={"duration": 0.1}, out=tmp_path, progress=False)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]


def test_resume_skips_finished_runs(tmp_path, monkeypatch):
    # Catches a resume that re-runs finished runs (the count of factory calls), that forgets
    # rows (the table), that keys runs by something other than settings + seed, or that does
    # not retry a run that raised.
    count = tmp_path / "calls.txt"
    monkeypatch.setattr(sys.modules[__name__], "_COUNT_FILE", str(count))
    out = tmp_path / "sweep"
    settings = {"duration": 0.4}

    def calls():
        return sorted(int(s) for s in count.read_text().split()) if count.exists() else []

    first = sh.sweep(raising_factory, seeds=[0, 1], settings=settings, executor="sequential", out=out, progress=False)
    assert first.attrs["executed"] == 2 and first.attrs["skipped"] == 0
    count.unlink()
    second = sh.sweep(raising_factory, seeds=[0, 1, 2], settings=settings, executor="sequential", out=out,
                      progress=False)
    assert second.attrs["executed"] == 2 and second.attrs["skipped"] == 1   # seed 1 (raised) again, seed 2 new
    # seed 0 built once to check the settings (it is the first seed), not run; 1 and 2 run
    assert calls() == [0, 1, 2]
    pd.testing.assert_frame_equal(_metrics(second.iloc[:1]), _metrics(first.iloc[:1]))
    on_disk = pd.read_parquet(out / sweeps.RESULTS_FILE)
    pd.testing.assert_frame_equal(_metrics(on_disk), _metrics(second))
    # Each finished run's row and telemetry, under its key.
    key = second.loc[second["seed"] == 2, "key"].item()
    saved = sh.SimResult.load(out / "runs" / f"{key}.npz")
    assert saved.seed == 2 and saved.summary()["height_range"] == second.loc[2, "height_range"]
    assert json.loads((out / "runs" / f"{key}.json").read_text())["seed"] == 2
    # Another setting is another run.
    third = sh.sweep(raising_factory, seeds=[0], settings={"duration": 0.3}, executor="sequential", out=out,
                     progress=False)
    assert third.attrs["executed"] == 1


def test_a_modified_scenario_is_sent_as_its_settings(sequential):
    # Catches a Scenario object whose changes are lost on the way to the workers.
    s = sh.scenarios.snapshot_2d()
    s.set("duration", 0.8).set("snapshot_time", 0.4)
    t = sh.sweep(s, seeds=[1], grid={"wind.w20": [5.0]}, executor="sequential", progress=False)
    ref = sequential.iloc[[3]].reset_index(drop=True)
    pd.testing.assert_frame_equal(_metrics(t)[list(ref.columns.drop(list(VOLATILE)))], _metrics(ref))
    s.config.texture = np.zeros((64, 64), np.uint8)
    with pytest.raises(ValueError, match="texture array"):
        sh.sweep(s, seeds=[1], executor="sequential", progress=False)
    s = sh.scenarios.snapshot_2d().set("texture", np.zeros((64, 64), np.uint8))
    with pytest.raises(ValueError, match="texture array"):
        sh.sweep(s, seeds=[1], executor="sequential", progress=False)
    s = sh.scenarios.snapshot_2d()   # events are no dotted-key setting
    s.config.events = [sh.Event(1.0, sh.EventKind.take_snapshot)]
    with pytest.raises(ValueError, match="cannot be sent as dotted keys"):
        sh.sweep(s, seeds=[1], executor="sequential", progress=False)


def test_parsers():
    assert sweeps.parse_seeds("0:3") == [0, 1, 2] and sweeps.parse_seeds("4,2") == [4, 2]
    assert sweeps.parse_seeds(2) == [0, 1] and sweeps.parse_seeds(range(3, 5)) == [3, 4]
    assert sweeps.parse_seeds(np.int64(2)) == [0, 1]
    for bad in ("a:b", "-1", [1, 1], 0, [2.5], 2.5, None, True, b"\x00\x07"):
        with pytest.raises(ValueError):
            sweeps.parse_seeds(bad)
    for workers in (0, -1, 2.5, "2", True):   # (0 is no "one a CPU": None is)
        with pytest.raises(ValueError, match="workers must be an integer of at least 1"):
            sh.sweep("snapshot-2d", seeds=1, workers=workers, executor="sequential", progress=False)
        with pytest.raises(ValueError, match="workers must be an integer of at least 1"):
            sweeps.local_pool(workers)
    assert sweeps.parse_grid_values("0,2.5,5") == [0, 2.5, 5]
    assert sweeps.parse_grid_values("5") == [5]
    assert sweeps.parse_grid_values("paper,accurate") == ["paper", "accurate"]
    assert sweeps.parse_grid_values("[1,0,0],[0,1,0]") == [[1, 0, 0], [0, 1, 0]]
    assert sweeps.parse_grid_values("True,False") == [True, False]
    assert sweeps.expand_grid({"a": [1, 2], "b": ["x", "y"]}) == [
        {"a": 1, "b": "x"}, {"a": 1, "b": "y"}, {"a": 2, "b": "x"}, {"a": 2, "b": "y"}]
    with pytest.raises(ValueError):
        sweeps.expand_grid({"a": 5})
    # The key depends on the scenario, the settings and the seed, not on their order or types.
    k = sweeps.run_key("snapshot-2d", {"a": 1, "b": np.float64(2.0)}, 3)
    assert k == sweeps.run_key("snapshot-2d", {"b": 2.0, "a": 1}, 3)
    assert k != sweeps.run_key("snapshot-2d", {"a": 1, "b": 2.0}, 4) != sweeps.run_key("snapshot-3d", {"a": 1, "b": 2.0}, 3)


def test_cli_writes_table_and_figures(tmp_path, capsys):
    # Catches the CLI not registering `sweep`, a --set grid parsed wrongly, or missing files.
    out = tmp_path / "cli"
    code = cli.main(["sweep", "snapshot-2d", "--seeds", "0:2", "--set", "wind.w20=0,5", "--set", "duration=0.8",
                     "--set", "snapshot_time=0.4", "--workers", "1", "--out", str(out), "--quiet", "--no-telemetry"])
    assert code == 0
    table = pd.read_parquet(out / "results.parquet")
    assert len(table) == 4 and list(table["wind.w20"]) == [0, 0, 5, 5] and table["completed"].all()
    figures = sorted(p.name for p in (out / "figures").glob("*.png"))
    assert "completed.png" in figures and "max_distance_from_snapshot.png" in figures
    assert not list((out / "runs").glob("*.npz"))
    assert "4 completed, 0 raised" in capsys.readouterr().out
    # Again: everything is already there.
    assert cli.main(["sweep", "snapshot-2d", "--seeds", "0:2", "--set", "wind.w20=0,5", "--set", "duration=0.8",
                     "--set", "snapshot_time=0.4", "--out", str(out), "--quiet", "--no-figures"]) == 0
    assert "(0 run now, 4 already in" in capsys.readouterr().out
    # user mistakes: one line on stderr and exit status 2 (cli.UsageError), no traceback
    for argv, message in ((["--set", "wind.gust=1,2"], "unknown setting"), (["--set", "duration"], "KEY=V1")):
        assert cli.main(["sweep", "snapshot-2d", *argv, "--out", str(tmp_path / "bad"), "--quiet"]) == 2
        err = capsys.readouterr().err
        assert message in err and err.count("\n") == 1, err
    assert not (tmp_path / "bad").exists()


def test_cli_scheduler_address(tmp_path, capsys):
    # Catches --scheduler not reaching the Dask path (the rows say which worker ran them).
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False, protocol="tcp", host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        code = cli.main(["sweep", "snapshot-2d", "--seeds", "0:2", "--set", "duration=0.3", "--scheduler",
                         cluster.scheduler_address, "--out", str(tmp_path / "dask"), "--quiet", "--no-figures"])
    assert code == 0
    table = pd.read_parquet(tmp_path / "dask" / "results.parquet")
    assert len(table) == 2 and table["completed"].all()
    assert all(w.startswith("tcp://127.0.0.1:") for w in table["worker"])
