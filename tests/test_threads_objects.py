"""Thread rules of the objects whose long calls release the GIL.

- Helicopter, SnapshotTracker (vision.Snapshot), the Dryden generator: one call at a time. While
  a long call (run / match / sample) runs in one thread, any call that changes the object, or
  reads its changing state, from another thread raises RuntimeError ("... is busy"), and the
  long call ends exactly as if alone.
- Renderer: calls from several threads are serialised by its lock; each gets its own image.
- I2A: holds no state between calls (its scratch is thread_local): any number of threads may
  use one I2A at once, with the results of sequential calls.
- Rng: every call holds the GIL, so calls are serialised: the draws of several threads are
  whole, disjoint pieces of the one stream.
- Two closed loops in two threads give the sequential results.

ClosedLoop's own rules (live telemetry, a second run) are tests/test_sim_threads.py. Both files
run under AddressSanitizer in scripts/sanitize.sh.
"""
from __future__ import annotations

import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import snaphover as sh
from snaphover import _core, scenarios


def wait_until_running(obj, worker, timeout=60.0):
    """True once `obj.running` (the long call has started), False if the worker ended first."""
    deadline = time.monotonic() + timeout
    while not obj.running:
        if not worker.is_alive() or time.monotonic() > deadline:
            return False
        time.sleep(0)
    return True


def texture(seed=3, size=512):
    """Pink-noise texture (uint8): structure for I2A at every scale."""
    return sh.testing.procedural_texture("pink", size=size, seed=seed).astype(np.uint8)


# ---- Helicopter ---------------------------------------------------------------------------


def trimmed_helicopter():
    h = sh.Helicopter()
    trim = h.trim_hover()
    h.reset(trim)
    return h, trim


def test_helicopter_calls_during_run_raise_busy_and_leave_the_run_intact():
    # Breakage caught: without the guard, step()/reset()/_assign() during run() (which runs
    # without the GIL) change the state under the running thread (another result, a wrong step
    # count), and _assign from a helicopter with another dt reallocates the delay line run() is
    # writing (heap-use-after-free without the busy guard; seen by hand).
    n = 100_000
    h, trim = trimmed_helicopter()
    done = []
    worker = threading.Thread(target=lambda: done.append(h.advance(n, trim.controls)))
    worker.start()
    if not wait_until_running(h, worker):
        worker.join()
        pytest.fail("run() ended before the checks (too fast a machine?)")
    other = sh.Helicopter(dt=0.0005)
    calls = {
        "run": lambda: h.run(10, trim.controls),
        "advance": lambda: h.advance(10, trim.controls),
        "step": lambda: h.step(trim.controls),
        "reset": lambda: h.reset(trim),
        "_assign": lambda: h.core._assign(other.core),
        "copy": lambda: h.copy(),
        "state": lambda: h.state,
        "record": lambda: h.record(),
        "steps": lambda: h.steps,
        "time": lambda: h.time,
        "rotor_outputs": lambda: h.rotor_outputs(),
        "specific_force_body": lambda: h.specific_force_body(),
    }
    raised = []
    for name, call in calls.items():
        if not h.running:
            break
        with pytest.raises(RuntimeError, match="Helicopter is busy"):
            call()
        raised.append(name)
    # what does not depend on the state stays readable meanwhile
    assert h.dt == 1e-3 and h.params.mass > 0 and h.delay_steps == 40
    worker.join()
    assert raised == list(calls), f"run() ended after {raised}"
    assert done == [n] and h.steps == n and not h.running
    reference, _ = trimmed_helicopter()
    reference.advance(n, trim.controls)
    np.testing.assert_array_equal(h.record(), reference.record())  # the run was not disturbed
    other.core._assign(h.core)  # idle again: copies as usual
    np.testing.assert_array_equal(other.record(), reference.record())


def test_helicopters_in_threads_give_the_sequential_results():
    # Breakage caught: shared state between Helicopter objects (a static scratch in the model)
    # would mix the threads' integrations.
    def fly(k):
        h, trim = trimmed_helicopter()
        controls = np.tile(trim.controls.to_array(), (5000, 1))
        controls[:, 0] += 0.002 * np.sin(np.arange(5000) * 0.01 * (k + 1))
        return h.run(5000, controls).to_dict()

    expected = [fly(k) for k in range(4)]
    with ThreadPoolExecutor(4) as pool:
        got = list(pool.map(fly, range(4)))
    for want, have in zip(expected, got):
        for key in want:
            np.testing.assert_array_equal(have[key], want[key], err_msg=key)


# ---- Renderer -----------------------------------------------------------------------------


def test_one_renderer_from_many_threads_gives_the_sequential_images():
    # Breakage caught: without the renderer's lock two threads draw in its one GL context at
    # once: mixed images or a crash inside llvmpipe.
    renderer = sh.Renderer(sh.Camera(width=96, height=80), sh.Ground.default())
    poses = [((0.013 * i, -0.021 * i, -0.8 - 0.02 * i), (0.01 * (i % 5), -0.012 * (i % 3), 0.07 * i))
             for i in range(24)]
    expected = [renderer.render(p, e, rgb=(i % 2 == 1)) for i, (p, e) in enumerate(poses)]

    def draw(i):
        p, e = poses[i]
        return renderer.render(p, e, rgb=(i % 2 == 1))

    with ThreadPoolExecutor(4) as pool:
        got = list(pool.map(draw, range(len(poses))))
    for i, (want, have) in enumerate(zip(expected, got)):
        np.testing.assert_array_equal(have, want, err_msg=f"pose {i}")


# ---- I2A ----------------------------------------------------------------------------------


def test_one_i2a_in_many_threads_gives_the_sequential_results():
    # Breakage caught: scratch shared between threads (prefilter.cpp's thread_local boxcar sums
    # made static, say) mixes the threads' sums: wrong flows, or a heap overflow when the
    # images' sizes differ (two sizes here).
    source = texture()
    i2a = sh.I2A.accurate()
    pairs = []
    for k in range(8):
        size = 200 if k % 2 else 256
        r0, c0 = 40 + 3 * k, 60 + 2 * k
        ref = source[r0:r0 + size, c0:c0 + size]
        cur = source[r0 + 2 + k % 3:r0 + 2 + k % 3 + size, c0 + 1:c0 + 1 + size]
        pairs.append((ref, cur))

    def measure(k):
        ref, cur = pairs[k % len(pairs)]
        t = i2a.translation(ref, cur)
        f = i2a.flow_field(ref, cur)
        s = i2a.similarity(ref, cur)
        level = i2a.prepare(cur).level(0)
        return (t.dx, t.dy, t.valid), (f.u, f.v), (s.dx, s.dy, s.scale, s.rotation), level

    expected = [measure(k) for k in range(len(pairs))]
    with ThreadPoolExecutor(4) as pool:
        got = list(pool.map(measure, range(3 * len(pairs))))
    for k, have in enumerate(got):
        want = expected[k % len(pairs)]
        assert have[0] == want[0] and have[2] == want[2], k
        np.testing.assert_array_equal(have[1][0], want[1][0])
        np.testing.assert_array_equal(have[1][1], want[1][1])
        np.testing.assert_array_equal(have[3], want[3])


# ---- Snapshot tracker ---------------------------------------------------------------------


def test_snapshot_capture_or_match_during_a_match_raises_busy():
    # Breakage caught: capture() during a match (which runs without the GIL) replaced the
    # snapshot the match was reading: heap-use-after-free, a crash (seen by hand without the guard); two
    # matches at once raced on the warm start.
    source = texture(size=1600)
    i2a = sh.I2A.accurate()
    snapshot = sh.Snapshot(i2a)
    reference = i2a.prepare(source[:1500, :1500])
    snapshot.capture(reference)
    tracker = snapshot._tracker
    current = i2a.prepare(source[5:1505, 3:1503])
    results = []
    stop = threading.Event()

    def matches():
        while not stop.is_set() and len(results) < 200:
            results.append(tracker.match(current))

    worker = threading.Thread(target=matches)
    worker.start()
    # capture() is given the same snapshot again, so that a call landing between two matches
    # changes nothing measured
    calls = {"capture": lambda: tracker.capture(reference), "match": lambda: tracker.match(current),
             "last": lambda: tracker.last, "captured": lambda: tracker.captured,
             "Snapshot.displacement": lambda: snapshot.displacement(current),
             "Snapshot.capture": lambda: snapshot.capture(reference)}
    raised = []
    try:
        for name, call in calls.items():
            if not wait_until_running(tracker, worker):
                break
            try:
                call()
            except RuntimeError as e:
                assert "SnapshotTracker is busy" in str(e)
                raised.append(name)
    finally:
        stop.set()
        worker.join()
    assert len(raised) >= len(calls) - 1, f"only {raised} met a running match"
    assert snapshot.captured and snapshot.reference is reference  # a refused capture changed nothing
    # every match measured against the one snapshot: the same displacement, (-3, -5) px
    alone = _core.SnapshotTracker(i2a.params, sh.vision.LockParams(), False)
    alone.capture(reference)
    want = alone.match(current)
    assert want.fit.dx == pytest.approx(-3.0, abs=0.05) and want.fit.dy == pytest.approx(-5.0, abs=0.05)
    assert results and all(m.valid for m in results)
    for m in results:
        assert (m.fit.dx, m.fit.dy) == pytest.approx((want.fit.dx, want.fit.dy), abs=1e-3)


# ---- Dryden and Rng -----------------------------------------------------------------------


def test_dryden_calls_during_sample_raise_busy_and_leave_the_series_intact():
    # Breakage caught: step()/reset() during sample() (GIL released) advanced the same filter
    # state from two threads: a series that is not the seed's.
    n = 300_000
    gusts = sh.Dryden(w20=3.0, seed=7)
    generator = gusts.generator(1e-3)
    out = []
    worker = threading.Thread(target=lambda: out.append(generator.sample(n, True, False)))
    worker.start()
    if not wait_until_running(generator, worker):
        worker.join()
        pytest.fail("sample() ended before the checks")
    calls = {"step": generator.step, "reset": generator.reset, "sample": lambda: generator.sample(5),
             "gust_ned": generator.gust_ned, "time": lambda: generator.time}
    raised = []
    for name, call in calls.items():
        if not generator.running:
            break
        with pytest.raises(RuntimeError, match="Dryden is busy"):
            call()
        raised.append(name)
    worker.join()
    assert raised == list(calls), f"sample() ended after {raised}"
    np.testing.assert_array_equal(out[0], gusts.generator(1e-3).sample(n, True, False))


def test_rng_draws_from_threads_are_whole_pieces_of_one_stream():
    # Breakage caught: with the GIL released during a draw, two threads advanced one xoshiro
    # state at once: repeated or lost numbers, pieces that are not the stream's.
    chunk, per_thread, threads = 200_000, 10, 4
    rng = sh.Rng(11)
    pieces = [[] for _ in range(threads)]

    def draw(k):
        for _ in range(per_thread):
            pieces[k].append(rng.uniform(chunk))

    workers = [threading.Thread(target=draw, args=(k,)) for k in range(threads)]
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    stream = sh.Rng(11).uniform(chunk * per_thread * threads)
    starts = {stream[i * chunk]: i for i in range(per_thread * threads)}
    seen = set()
    for piece in (p for ps in pieces for p in ps):
        i = starts.get(piece[0])
        assert i is not None, "a piece that does not start where a piece of the stream does"
        np.testing.assert_array_equal(piece, stream[i * chunk:(i + 1) * chunk])
        seen.add(i)
    assert len(seen) == per_thread * threads  # every piece once: nothing lost or repeated


# ---- closed loops ---------------------------------------------------------------------------


def test_two_closed_loops_in_two_threads_give_the_sequential_results():
    # Breakage caught: state shared between loops (renderers' contexts, the image buffer cache,
    # I2A scratch) would make a loop's telemetry depend on the other running beside it.
    def fly(seed):
        loop = scenarios.get("snapshot-2d", seed=seed, overrides={"duration": 1.0}).build()
        loop.run()
        return loop.telemetry()

    expected = [fly(1), fly(2)]
    with ThreadPoolExecutor(2) as pool:
        got = list(pool.map(fly, [1, 2]))
    for want, have in zip(expected, got):
        for key in want:
            np.testing.assert_array_equal(have[key], want[key], err_msg=key)
