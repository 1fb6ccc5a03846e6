"""sh.sweep loses nothing to faults: a worker process that dies (local pool, Dask) and a saved
run that was damaged (resume)."""
from __future__ import annotations

import json
import os

import pytest
from sweep_faults import KILL_ENV, dying_factory, kill_spec, starts

import snaphover as sh
from snaphover import cli, sweeps

pd = pytest.importorskip("pandas")

# Four short runs that differ (in gusty air the seed changes the wind); the snapshot at 0.2 s
# so that the hold metrics exist.
SETTINGS = {"duration": 0.4, "snapshot_time": 0.2, "wind.w20": 5.0}
VOLATILE = ("wall_time", "worker")


def _metrics(table):
    return table[[c for c in table.columns if c not in VOLATILE]].reset_index(drop=True)


@pytest.fixture(scope="module")
def reference():
    # (no KILL_ENV here, and a run never kills the test's own process: see sweep_faults)
    return sh.sweep(dying_factory, seeds=6, settings=SETTINGS, executor="sequential", progress=False)


def test_reference_runs_differ(reference):
    # (so that the equal tables below are not equal by accident)
    assert reference["completed"].all() and reference["max_distance_from_snapshot"].nunique() == 6


# --- a worker process that dies -------------------------------------------------------------------
def test_local_pool_runs_again_the_runs_of_a_worker_that_died(reference, tmp_path, monkeypatch):
    # Catches one dead worker failing the rest of the sweep (every run in flight or queued an
    # error row with BrokenProcessPool), a lost run not run again, and the runs finished
    # before the death lost or run again (the count of run starts).
    monkeypatch.setenv(KILL_ENV, kill_spec(tmp_path, once=[1]))
    with pytest.warns(RuntimeWarning, match="a worker process of the sweep's pool died") as record:
        t = sh.sweep(dying_factory, seeds=4, settings=SETTINGS, workers=2, progress=False, out=tmp_path / "out")
    assert (tmp_path / "died-1").exists()   # seed 1's run did kill its worker
    pd.testing.assert_frame_equal(_metrics(t), _metrics(reference.iloc[:4]))
    assert t["worker"].str.len().gt(0).all()
    # Seed 1 ran twice; besides it only the one other run in flight when the worker died (two
    # workers) could have been started again.
    seen = starts(tmp_path)
    assert seen.count(1) == 2 and sorted(set(seen)) == [0, 1, 2, 3] and len(seen) <= 4 + 2, seen
    # (a run the pool held but had not started yet is run again too: retried, not restarted)
    assert 1 <= len(seen) - 4 <= t.attrs["retried"] <= 2
    # The death is traced to its run (the worker's exit status, the file its run left).
    key = t.loc[t["seed"] == 1, "key"].item()
    assert any(f"{key} killed its worker (pid " in str(w.message) and "exit status 70), 1 time of 3" in str(w.message)
               for w in record), [str(w.message) for w in record]
    row = json.loads((tmp_path / "out" / "runs" / f"{t.loc[t['seed'] == 1, 'key'].item()}.json").read_text())
    assert row["retries"] == 1   # the row on disk says it was run again


@pytest.mark.parametrize("traced", [True, False], ids=["traced", "not-traced"])
def test_local_pool_a_run_that_always_kills_its_worker_becomes_an_error_row(reference, tmp_path, monkeypatch,
                                                                            traced):
    # Catches a run that kills every worker it gets being retried for ever or its row not
    # saying why, and the runs in the pool beside it charged with its deaths (seed 0 runs
    # beside the killer, seed 1, in the first pool: were each death in the pool counted
    # against every run in it, seed 0 would be given up with it). Not traced (no exit status
    # to go by, e.g. not POSIX): the runs the pool held are run again each alone.
    monkeypatch.setenv(KILL_ENV, kill_spec(tmp_path, always=[1]))
    monkeypatch.setattr(sweeps, "MAX_WORKER_DEATHS", 2)
    if not traced:
        monkeypatch.setattr(sweeps, "_dead_workers", lambda processes, marks: {})
    with pytest.warns(RuntimeWarning, match="died"):
        t = sh.sweep(dying_factory, seeds=3, settings=SETTINGS, workers=2, progress=False)
    bad = (t["seed"] == 1).to_numpy()
    row = t[bad].iloc[0]
    assert row["status"] == "error" and not row["completed"]
    assert "the worker process died running this run 2 times" in row["error"], row["error"]
    assert ("exit status 70" if traced else "the only run in the pool") in row["error"], row["error"]
    assert pd.isna(row["max_distance_from_snapshot"])
    # (the error row's NaN makes the integer metrics floats)
    pd.testing.assert_frame_equal(_metrics(t[~bad]), _metrics(reference.iloc[:3][~bad]), check_dtype=False)
    # Traced, each of its deaths is charged; not, it ran twice alone and at most once beside
    # another run.
    assert (starts(tmp_path).count(1) == 2) if traced else (2 <= starts(tmp_path).count(1) <= 3), starts(tmp_path)


def test_local_pool_gives_up_when_every_worker_dies(tmp_path, monkeypatch):
    # Catches a sweep whose workers all die (a broken GL driver, say) retrying every run
    # MAX_WORKER_DEATHS times, pool after pool: after two runs in a row that killed their
    # workers, nothing finished in between, the next is run alone, dies too, and the rest are
    # error rows, not run.
    monkeypatch.setenv(KILL_ENV, kill_spec(tmp_path, always=[0, 1, 2, 3, 4]))
    monkeypatch.setattr(sweeps, "MAX_WORKER_DEATHS", 1)
    with pytest.warns(RuntimeWarning) as record:
        t = sh.sweep(dying_factory, seeds=5, settings=SETTINGS, workers=1, progress=False)
    assert any("the next, run alone, killed its worker too" in str(w.message) for w in record)
    assert (t["status"] == "error").all()
    assert t["error"].str.contains("died running this run 1 time ").sum() == 3
    assert t["error"].str.contains("not run: the worker processes keep dying").sum() == 2
    assert starts(tmp_path) == [0, 1, 2]


def test_local_pool_two_killers_side_by_side_leave_the_rest_to_run(reference, tmp_path, monkeypatch):
    # Catches the "every worker dies" cut-off taking two neighbouring runs that each kill their
    # worker for a dying machine: the healthy runs after them (seeds 3 and 4) ending as error
    # rows without being run, as they did when two killers in a row were enough to give up.
    monkeypatch.setenv(KILL_ENV, kill_spec(tmp_path, always=[1, 2]))
    monkeypatch.setattr(sweeps, "MAX_WORKER_DEATHS", 2)
    with pytest.warns(RuntimeWarning, match="died"):
        t = sh.sweep(dying_factory, seeds=5, settings=SETTINGS, workers=2, progress=False)
    bad = t["seed"].isin([1, 2]).to_numpy()
    assert (t.loc[bad, "status"] == "error").all(), t[["seed", "status", "error"]]
    assert t.loc[bad, "error"].str.contains("the worker process died running this run 2 times").all()
    pd.testing.assert_frame_equal(_metrics(t[~bad]), _metrics(reference.iloc[:5][~bad]), check_dtype=False)


def test_dask_cluster_runs_again_the_runs_of_a_worker_that_died(reference, tmp_path, monkeypatch):
    # Catches a Dask sweep that loses a run when its worker dies (Dask reschedules it on
    # another worker; the nanny starts a new worker), a new worker without the sweep's worker
    # setup (LP_NUM_THREADS), and a run that kills every worker (Dask's KilledWorker) ending
    # the whole sweep instead of being its error row.
    distributed = pytest.importorskip("distributed")
    import dask

    monkeypatch.setenv(KILL_ENV, kill_spec(tmp_path, once=[1], always=[5]))
    # The workers must get the sweep's own LP_NUM_THREADS, not one inherited from this process:
    # the reference's first GL context set it in the C environment (the core's default;
    # os.environ does not see it), and earlier tests may have set it in os.environ; the
    # sweep keeps a value it inherits as if it were the user's.
    monkeypatch.delenv("LP_NUM_THREADS", raising=False)
    os.unsetenv("LP_NUM_THREADS")
    # allowed-failures 1: a run is given up after 2 deaths (the default, 3, takes 4 worker
    # restarts); worker-saturation 1.0: a worker holds only the run it runs, so a run queued
    # behind a killer is not counted as a suspect of its deaths.
    with dask.config.set({"distributed.scheduler.allowed-failures": 1,
                          "distributed.scheduler.worker-saturation": 1.0}), \
            distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                     dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        t = sh.sweep(dying_factory, seeds=4, settings=SETTINGS, executor=client, progress=False)
        assert (tmp_path / "died-1").exists() and starts(tmp_path).count(1) == 2
        pd.testing.assert_frame_equal(_metrics(t), _metrics(reference.iloc[:4]))
        alive = sorted(set(t["worker"]) & set(client.scheduler_info()["workers"]))
        assert alive and set(client.run(lambda: os.environ.get("LP_NUM_THREADS"),
                                        workers=alive).values()) == {str(sweeps.llvmpipe_threads(2))}
        u = sh.sweep(dying_factory, seeds=[4, 5], settings=SETTINGS, executor=client, progress=False)
    assert u.loc[u["seed"] == 4, "completed"].item()
    pd.testing.assert_frame_equal(_metrics(u[u["seed"] == 4]), _metrics(reference[reference["seed"] == 4]),
                                  check_dtype=False)
    error = u.loc[u["seed"] == 5, "error"].item()
    assert u.loc[u["seed"] == 5, "status"].item() == "error"
    assert error.startswith("KilledWorker: the worker process died running this run 2 times"), error


# --- a damaged saved run --------------------------------------------------------------------------
def test_resume_runs_again_a_run_whose_saved_files_are_damaged(tmp_path):
    # Catches a resume that skips (and carries as fine) a run whose runs/<key>.npz was cut
    # short or changed while its .json is intact, or whose .json is unreadable; and one that
    # does so silently.
    out = tmp_path / "sweep"
    kw = dict(seeds=4, settings=SETTINGS, executor="sequential", out=out, progress=False)
    first = sh.sweep("snapshot-2d", **kw)
    runs = out / "runs"
    key = list(first["key"])
    truncated = runs / f"{key[1]}.npz"
    cut = len(truncated.read_bytes()) // 2
    truncated.write_bytes(truncated.read_bytes()[:cut])
    changed = runs / f"{key[2]}.npz"   # same size, one byte changed
    data = bytearray(changed.read_bytes())
    data[len(data) // 2] ^= 0xFF
    changed.write_bytes(bytes(data))
    (runs / f"{key[3]}.json").write_text('{"key": "', encoding="utf-8")   # cut short
    with pytest.warns(RuntimeWarning) as record:
        second = sh.sweep("snapshot-2d", **kw)
    assert second.attrs["executed"] == 3 and second.attrs["skipped"] == 1 and second.attrs["damaged"] == 3
    pd.testing.assert_frame_equal(_metrics(second), _metrics(first))
    messages = "\n".join(str(w.message) for w in record)
    assert f"{key[1]}.npz is {cut} bytes" in messages, messages
    assert f"{key[2]}.npz does not match its checksum" in messages and f"{key[3]}.json" in messages, messages
    for k in key[1:]:   # the files are whole again
        assert sh.SimResult.load(runs / f"{k}.npz").summary()["frames"] > 0
    # Nothing damaged: nothing run, nothing said.
    third = sh.sweep("snapshot-2d", **kw)
    assert third.attrs["executed"] == 0 and third.attrs["damaged"] == 0
    # Whole files of another run (copied over, say), and a row that names no run: run again.
    for suffix in (".json", ".npz"):
        (runs / f"{key[1]}{suffix}").write_bytes((runs / f"{key[0]}{suffix}").read_bytes())
    (runs / f"{key[2]}.json").write_text('{"status": "ok"}', encoding="utf-8")
    with pytest.warns(RuntimeWarning) as record:
        fourth = sh.sweep("snapshot-2d", **kw)
    assert fourth.attrs["executed"] == 2 and fourth.attrs["damaged"] == 2
    pd.testing.assert_frame_equal(_metrics(fourth), _metrics(first))
    messages = "\n".join(str(w.message) for w in record)
    assert f"the row of run {key[0]!r}" in messages and "the row of run None" in messages, messages


def test_resume_reads_the_telemetry_of_an_old_row_without_a_checksum(tmp_path):
    # Catches a row of an older version (no recorded size or checksum) being trusted whatever
    # its .npz: its zip CRCs are checked instead; and a row that saved no telemetry being run
    # again for the lack of one.
    out = tmp_path / "sweep"
    kw = dict(seeds=3, settings=SETTINGS, executor="sequential", out=out, progress=False)
    first = sh.sweep("snapshot-2d", **kw)
    runs = out / "runs"
    key = list(first["key"])
    for k in key:
        path = runs / f"{k}.json"
        row = json.loads(path.read_text())
        del row["npz"]
        path.write_text(json.dumps(row))
    npz = runs / f"{key[0]}.npz"
    data = bytearray(npz.read_bytes())
    data[len(data) // 2] ^= 0xFF   # inside a member: the CRC check fails
    npz.write_bytes(bytes(data))
    (runs / f"{key[1]}.npz").unlink()   # (an old row may have saved none: trusted)
    with pytest.warns(RuntimeWarning, match=f"{key[0]}.npz fails its zip check"):
        second = sh.sweep("snapshot-2d", **kw)
    assert second.attrs["executed"] == 1 and second.attrs["damaged"] == 1
    pd.testing.assert_frame_equal(_metrics(second), _metrics(first))
    # A new row that saved no telemetry says so: no .npz is no damage.
    nothing = tmp_path / "none"
    sh.sweep("snapshot-2d", **{**kw, "out": nothing, "save_telemetry": False})
    assert not list((nothing / "runs").glob("*.npz"))
    again = sh.sweep("snapshot-2d", **{**kw, "out": nothing})
    assert again.attrs["executed"] == 0 and again.attrs["damaged"] == 0


def test_cli_summary_counts_runs_done_again(tmp_path, capsys, monkeypatch):
    # Catches `snaphover sweep` not saying that it ran saved runs again (damaged) or runs
    # whose worker died (retried).
    out = tmp_path / "cli"
    argv = ["sweep", "snapshot-2d", "--seeds", "0:2", "--set", "duration=0.3", "--workers", "1", "--out", str(out),
            "--quiet", "--no-figures"]
    assert cli.main(argv) == 0
    capsys.readouterr()
    npz = next((out / "runs").glob("*.npz"))
    npz.write_bytes(npz.read_bytes()[:100])
    with pytest.warns(RuntimeWarning):
        assert cli.main(argv) == 0
    text = capsys.readouterr().out
    assert "2 runs (1 run now, 1 already in" in text and "; 1 saved run was damaged and run again)" in text, text
    # The CLI's sweep with runs that kill their worker once (scenario names are the CLI's only
    # scenarios, so the factory is put in behind it).
    real = sweeps.sweep
    monkeypatch.setattr(sweeps, "sweep", lambda scenario, **kw: real(dying_factory, **kw))
    monkeypatch.setenv(KILL_ENV, kill_spec(tmp_path, once=[0]))
    with pytest.warns(RuntimeWarning):
        assert cli.main([*argv[:-3], str(tmp_path / "cli2"), "--quiet", "--no-figures"]) == 0
    text = capsys.readouterr().out
    assert "2 completed, 0 raised" in text and "; 1 started again after its worker process died)" in text, text
