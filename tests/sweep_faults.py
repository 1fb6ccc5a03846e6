"""A scenario factory whose runs kill their own worker process, for the sweep's fault tests.

:func:`dying_factory` is module-level so that the spawned workers of a local pool and of a
Dask ``LocalCluster`` can import it (they inherit the parent's ``sys.path`` and environment).
Which runs die is read from the environment variable :data:`KILL_ENV` when a run starts, as
JSON ``{"once": [seeds], "always": [seeds], "marker_dir": DIR}``: a run of a seed in ``once``
calls ``os._exit`` a few frames in the first time only (it leaves ``DIR/died-<seed>``, so the
run that follows succeeds), one of a seed in ``always`` every time; every run that starts adds
its seed to ``DIR/starts`` (:func:`starts`). Without the variable the
runs are plain snapshot-2d runs (the sequential reference). A run never kills the process that
started the sweep (only a child process: a pool's or a Dask nanny's worker).
"""
from __future__ import annotations

import json
import multiprocessing
import os
import pathlib

import snaphover as sh

KILL_ENV = "SNAPHOVER_TEST_KILL_SEEDS"
#: The exit status of a worker that killed itself.
EXIT_CODE = 70


def kill_spec(marker_dir, once=(), always=()) -> str:
    """The value of :data:`KILL_ENV` for these seeds."""
    return json.dumps({"once": list(once), "always": list(always), "marker_dir": str(marker_dir)})


def starts(marker_dir) -> list:
    """The seeds of the runs started (in a child process) since the variable was set, in order."""
    path = pathlib.Path(marker_dir) / "starts"
    return [int(s) for s in path.read_text().split()] if path.exists() else []


def _spec():
    text = os.environ.get(KILL_ENV)
    if not text or multiprocessing.parent_process() is None:
        return None
    return json.loads(text)


def _dies(seed: int) -> bool:
    spec = _spec()
    if spec is None:
        return False
    if seed in spec["always"]:
        return True
    if seed in spec["once"]:
        marker = pathlib.Path(spec["marker_dir"]) / f"died-{seed}"
        if not marker.exists():
            marker.write_text(str(os.getpid()))
            return True
    return False


class DyingScenario(sh.Scenario):
    """A Scenario whose run checks after its third frame whether to kill its process."""

    def run(self, progress=False, chunk_frames=25, callback=None, loop=None):
        spec = _spec()
        if spec is not None:
            with open(pathlib.Path(spec["marker_dir"]) / "starts", "a") as f:
                f.write(f"{self.seed}\n")

        def check(running):
            if running.frame >= 3 and _dies(self.seed):
                os._exit(EXIT_CODE)   # no cleanup, no exception: what a crash or `kill -9` leaves
        return super().run(progress, chunk_frames=3, callback=check, loop=loop)


def dying_factory(seed=0, overrides=None):
    """snapshot-2d, as a :class:`DyingScenario`."""
    s = sh.scenarios.snapshot_2d(seed=seed, overrides=overrides)
    dying = DyingScenario(s.name, s.config, s.seed, s.description)
    dying.texture_source = s.texture_source
    return dying
