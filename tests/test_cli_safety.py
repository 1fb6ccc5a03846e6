"""`snaphover run` never loses or muddles results and never answers a user's mistake with a
traceback.

Before: every mistake ended in a traceback or ``SystemExit(message)`` (exit status 1, the
status of a run that diverged); ``--out`` was checked only after the whole simulation; a second
run overwrote ``summary.json`` and ``telemetry.npz`` without a word and left the first run's
other figures beside them; files were written in place, so an interruption left half a file.
"""
from __future__ import annotations

import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import snaphover as sh
from snaphover import cli, settings

# A short, calm run: enough to write every file, cheap to repeat.
SHORT = ["--quiet", "--no-figures", "--set", "duration=0.2", "--set", "snapshot_time=0.1", "--set", "w20=1.0"]


def _run(out, *extra):
    return cli.main(["run", "snapshot-2d", "--out", str(out), *SHORT, *extra])


@pytest.fixture
def no_simulation(monkeypatch):
    """Scenario.run raises: a test using it proves the CLI stopped before simulating."""
    def refuse(*args, **kwargs):
        raise AssertionError("the simulation ran although the command should have stopped before it")

    monkeypatch.setattr(settings.Scenario, "run", refuse)


# ---- item 8: every user mistake is one line on stderr and exit status 2 -------------------------
MISTAKES = [
    (["--seed", "-1"], "seed"),
    (["--seed", str(2**64)], "seed"),
    (["--seed", "1.5"], "seed"),
    (["--set", "gains=/missing.json"], "gains file '/missing.json' does not exist"),
    (["--set", "gains=/proc/self/status"], "gains"),
    (["--set", "texture=/missing.png"], "texture file '/missing.png' does not exist"),
    (["--set", "duration=True"], "duration must be a number, got True"),
    (["--set", "flow.patch=2.5"], "flow.patch must be an integer"),
    (["--set", "wind.gust=3"], "unknown setting 'wind.gust'"),
    (["--set", "velocity_filter.gain=2"], r"velocity_filter.gain must be in \[0, 1\], got 2"),
    (["--set", "max_vision_gap=0"], "max_vision_gap"),
    (["--set", "duration"], "KEY=VALUE"),
    (["--set", "=3"], "KEY=VALUE"),
    (["--frobnicate"], "unrecognized arguments"),
]


@pytest.mark.parametrize("arguments, words", MISTAKES, ids=[" ".join(a) for a, _ in MISTAKES])
def test_a_mistake_is_one_line_and_exit_status_2(tmp_path, capsys, no_simulation, arguments, words):
    out = tmp_path / "out"
    code = cli.main(["run", "snapshot-2d", "--out", str(out), "--quiet", *arguments])
    err = capsys.readouterr().err
    assert code == 2
    assert len(err.strip().splitlines()) == 1, err
    assert err.startswith(("snaphover run: error: ", "snaphover: error: ")) and "Traceback" not in err
    import re

    assert re.search(words, err), err
    assert not out.exists(), "nothing is written for a mistake"


def test_an_unknown_scenario_is_a_usage_error(capsys):
    assert cli.main(["run", "hover-4d"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "invalid choice: 'hover-4d'" in err


@pytest.mark.parametrize("arguments, words", [
    (["--seed", "-1"], "seed must be in"),
    (["--seed", str(2**64)], "seed must be in"),
    (["--set", "gains=/missing.json"], "missing.json"),
    (["--set", "duration=True"], "duration must be a number"),
])
def test_the_installed_command_exits_2_without_a_traceback(tmp_path, arguments, words):
    out = tmp_path / "out"
    proc = subprocess.run([sys.executable, "-m", "snaphover.cli", "run", "takeoff", "--out", str(out), "--quiet",
                           *arguments], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert words in proc.stderr and proc.stdout == ""
    assert not out.exists()


def test_help_states_the_exit_statuses(capsys):
    assert cli.main(["run", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "1 it completed but is not ok" in text and "2 a usage error" in text


def test_a_run_that_is_not_ok_exits_1(tmp_path, capsys):
    # Completed but not ok: vision lost over a flat ground (the run stops, and what it has is written).
    flat = tmp_path / "flat.png"
    import matplotlib.image

    matplotlib.image.imsave(flat, np.full((64, 64), 0.5), cmap="gray", vmin=0, vmax=1)
    code = cli.main(["run", "snapshot-2d", "--out", str(tmp_path / "out"), "--quiet", "--no-figures",
                     "--set", "duration=1.0", "--set", f"texture={flat}"])
    assert code == 1
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["status"].startswith("vision lost at t = 0.520 s: no texture")
    assert summary["vision_lost_at"] == pytest.approx(0.52)


# ---- item 7: --out is checked before the simulation ----------------------------------------------
def test_an_out_that_is_a_file_is_refused_before_running(tmp_path, capsys, no_simulation):
    target = tmp_path / "results"
    target.write_text("my notes")
    assert _run(target) == 2
    err = capsys.readouterr().err
    assert "is not a directory" in err and len(err.strip().splitlines()) == 1
    assert target.read_text() == "my notes"


@pytest.mark.parametrize("where", ["/proc/snaphover-out", "/proc/self", "/proc"])
def test_an_out_under_proc_is_refused_before_running(capsys, no_simulation, where):
    assert _run(where) == 2
    err = capsys.readouterr().err
    assert "cannot write to --out" in err and len(err.strip().splitlines()) == 1, err


def test_an_out_below_a_file_is_refused_and_leaves_nothing(tmp_path, capsys, no_simulation):
    (tmp_path / "file").write_text("x")
    assert _run(tmp_path / "file" / "a" / "b") == 2
    assert "cannot write to --out" in capsys.readouterr().err


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes through directory permissions")
def test_an_out_without_permission_is_refused_and_leaves_nothing(tmp_path, capsys, no_simulation):
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o500)
    try:
        assert _run(locked / "new" / "run") == 2
        assert "cannot write to --out" in capsys.readouterr().err
        assert not (locked / "new").exists()
    finally:
        locked.chmod(0o700)


def test_a_missing_out_is_created(tmp_path):
    out = tmp_path / "a" / "b" / "run"
    assert _run(out) == 0
    assert sh.SimResult.load(out / "telemetry.npz").ok


# ---- item 6: no silent overwrite; --force replaces this command's files only ---------------------
def test_an_earlier_run_is_not_overwritten_without_force(tmp_path, capsys, no_simulation):
    out = tmp_path / "run"
    out.mkdir()
    (out / "summary.json").write_text('{"earlier": true}')
    (out / "takeoff.png").write_bytes(b"earlier figure")
    assert _run(out) == 2
    err = capsys.readouterr().err
    assert "holds an earlier run's results" in err and "--force" in err
    assert (out / "summary.json").read_text() == '{"earlier": true}'
    assert (out / "takeoff.png").read_bytes() == b"earlier figure"


def test_force_replaces_this_command_s_files_and_leaves_others(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    (out / "telemetry.npz").write_bytes(b"an earlier, different run")
    (out / "takeoff.png").write_bytes(b"an earlier run's figure this run does not make")
    (out / ".summary.json.abc123.tmp").write_text("left by an interrupted run")
    (out / "notes.txt").write_text("mine")
    assert _run(out, "--force") == 0
    assert sh.SimResult.load(out / "telemetry.npz").scenario == "snapshot-2d"
    assert json.loads((out / "summary.json").read_text())["frames"] == 10
    assert not (out / "takeoff.png").exists() and not (out / ".summary.json.abc123.tmp").exists()
    assert (out / "notes.txt").read_text() == "mine"
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt", "summary.json", "telemetry.npz"]


def test_an_interrupted_forced_run_never_mixes_two_runs(tmp_path, monkeypatch, capsys):
    # Ctrl-C after the new telemetry is written: the earlier run's summary must not stay beside it.
    out = tmp_path / "run"
    out.mkdir()
    (out / "summary.json").write_text('{"earlier": true}')
    (out / "flow_and_snapshot.png").write_bytes(b"earlier figure")
    from snaphover import _files

    real = _files.atomic_write

    def interrupted(path, mode="wb"):
        if pathlib.Path(path).name == "summary.json":
            raise KeyboardInterrupt
        return real(path, mode)

    monkeypatch.setattr(_files, "atomic_write", interrupted)
    assert _run(out, "--force") == 130
    assert "interrupted" in capsys.readouterr().err
    assert sorted(p.name for p in out.iterdir()) == ["telemetry.npz"]
    assert sh.SimResult.load(out / "telemetry.npz").scenario == "snapshot-2d"


def test_an_empty_or_unrelated_directory_is_fine(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    assert _run(out) == 0 and (out / "notes.txt").read_text() == "mine"


# ---- item 6: atomic writes ----------------------------------------------------------------------
def test_an_interrupted_save_leaves_the_earlier_file_whole(tmp_path, monkeypatch):
    # Before: np.savez_compressed wrote telemetry.npz in place; interrupted, half a file remained.
    r = sh.scenarios.snapshot_2d(duration=0.1).run()
    path = r.save(tmp_path / "telemetry.npz")
    before = path.read_bytes()
    real = np.savez_compressed

    def interrupted(file, *args, **kwargs):
        real(file, *args, **kwargs)
        file.seek(100)
        file.truncate()  # half written ...
        raise KeyboardInterrupt  # ... when the user pressed Ctrl-C

    monkeypatch.setattr(np, "savez_compressed", interrupted)
    with pytest.raises(KeyboardInterrupt):
        r.save(path)
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["telemetry.npz"], "no temporary file left"


def test_atomic_write_keeps_the_old_file_on_error_and_the_usual_permissions(tmp_path):
    from snaphover._files import atomic_write

    path = tmp_path / "summary.json"
    path.write_text("old")
    with pytest.raises(RuntimeError):
        with atomic_write(path, "w") as handle:
            handle.write("new, half")
            raise RuntimeError("interrupted")
    assert path.read_text() == "old" and os.listdir(tmp_path) == ["summary.json"]
    with atomic_write(path, "w") as handle:
        handle.write("new")
    assert path.read_text() == "new"
    umask = os.umask(0)
    os.umask(umask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~umask


def test_figures_are_written_atomically(tmp_path, monkeypatch):
    # An interrupted figure leaves the earlier one whole and no temporary file.
    from snaphover import plotting

    r = sh.scenarios.snapshot_2d(duration=0.1).run()
    plotting.save_figures(r, tmp_path)
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    from matplotlib.figure import Figure

    def interrupted(self, fname, *args, **kwargs):
        fname.write(b"half a png")
        raise KeyboardInterrupt

    monkeypatch.setattr(Figure, "savefig", interrupted)
    with pytest.raises(KeyboardInterrupt):
        plotting.save_figures(r, tmp_path)
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before
    assert set(before) <= {f"{name}.png" for name in plotting.FIGURE_NAMES}
