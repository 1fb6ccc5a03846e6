"""I2A speed and accuracy against OpenCV on the same frame pairs, in one run.

    python benchmarks/vision.py [--pairs 30] [--repeat 5] [--markdown PATH]

Frame pairs: 400 x 400 views of the shipped grass rendered by sh.Renderer from 1 m at random
camera displacements (truth from Camera.project), and NumPy-warped procedural textures
(pink 1/f and blob noise) at random sub-pixel shifts. Shifts are split into |s| <= 16 px and
16 < |s| <= 70 px. Every method sees the same uint8 images and is timed on one core for the
whole isolated job (prefilter/convert both images + estimate):

- I2A paper: the paper's settings, single step.
- I2A accurate: coarse-to-fine iterative (isolated pairs), and "tracking": a drifting rendered
  sequence against a snapshot, warm-started from the previous frame, one prepare per frame.
- OpenCV phaseCorrelate on float32 images with a Hanning window (createHanningWindow).
  phaseCorrelate's inverse DFT produces denormal floats that make it several times slower;
  this script sets flush-to-zero and denormals-are-zero (MXCSR bits 15 and 6) in the calling
  thread before timing, by running `stmxcsr; or 0x8040; ldmxcsr` from an executable page via
  ctypes (x86-64 only; `np.seterr` and `cv2.setUseOptimized` do not touch MXCSR).
  cv2.setNumThreads(1) keeps OpenCV on this thread, so the flag applies and it uses one core.
- OpenCV DISOpticalFlow FAST and MEDIUM presets; translation = median of the dense flow.

Hard scenes: "smooth 1/f^4" (procedural_texture "smooth", std 6 gray levels
around 128) and "shapes" (piecewise-flat polygons and discs with sharp edges), 512 px tiles
displaced by exact sub-pixel Fourier shifts (testing.fourier_shift, centre 400 x 400 window,
nothing wraps) up to 40 px, quantised to uint8; the shipped grass photograph is shifted the
same way for comparison. They appear in the table as sets, and a summary prints I2A
accurate's median and max error per scene kind beside grass, with the pre-issue-12 accurate
mode (fine_prefilter=0, row_stride=2: level 0 of the 32 px prefilter, every 2nd row) measured
in the same process and its cost ratio.

    python benchmarks/vision.py --i2a-only   # I2A only, no OpenCV needed

Speed ratios are against phaseCorrelate. Numbers measured while other builds run are noisy.
"""
from __future__ import annotations

import argparse
import ctypes
import mmap
import platform
import time

import numpy as np
from _report import Report, add_markdown_option, cpu_model, options_note

import snaphover as sh
from snaphover.render import default_texture_path
from snaphover.testing import fourier_shift, procedural_texture, warp_bilinear

N = 400


def flush_denormals() -> int:
    """Set FTZ and DAZ in this thread's MXCSR; returns the new MXCSR."""
    if platform.machine() not in ("x86_64", "AMD64"):
        raise RuntimeError("flush_denormals: x86-64 only")
    code = bytes([
        0x48, 0x83, 0xEC, 0x08,              # sub rsp, 8
        0x0F, 0xAE, 0x1C, 0x24,              # stmxcsr [rsp]
        0x81, 0x0C, 0x24, 0x40, 0x80, 0, 0,  # or dword [rsp], 0x8040 (FTZ | DAZ)
        0x0F, 0xAE, 0x14, 0x24,              # ldmxcsr [rsp]
        0x8B, 0x04, 0x24,                    # mov eax, [rsp]
        0x48, 0x83, 0xC4, 0x08,              # add rsp, 8
        0xC3,                                # ret
    ])
    page = mmap.mmap(-1, mmap.PAGESIZE, prot=mmap.PROT_READ | mmap.PROT_WRITE | mmap.PROT_EXEC)
    page.write(code)
    function = ctypes.CFUNCTYPE(ctypes.c_uint32)(ctypes.addressof(ctypes.c_char.from_buffer(page)))
    mxcsr = function()
    flush_denormals._keep = (page, function)  # the page must outlive the call
    tiny = np.array([1e-30], np.float32) * np.float32(1e-10)
    if tiny[0] != 0.0:
        raise RuntimeError("flush-to-zero did not take effect")
    return mxcsr


def rendered_pairs(n: int, limit_lo: float, limit_hi: float, rng):
    camera = sh.Camera(N, N)
    renderer = sh.Renderer(camera, sh.Ground.default())
    level = np.zeros(3)
    pairs = []
    while len(pairs) < n:
        p0 = np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), -1.0])
        radius = rng.uniform(limit_lo, limit_hi) / camera.focal_px  # metres at 1 m
        angle = rng.uniform(0, 2 * np.pi)
        p1 = p0 + np.array([radius * np.cos(angle), radius * np.sin(angle), 0.0])
        g = np.array([[p0[0], p0[1], 0.0]])
        truth = camera.project(g, p1, level)[0] - camera.project(g, p0, level)[0]
        pairs.append((renderer.render(p0, level).copy(), renderer.render(p1, level).copy(), truth))
    return pairs, camera, renderer


def warped_pairs(kind: str, n: int, limit_lo: float, limit_hi: float, rng):
    texture = procedural_texture(kind, 640, seed=int(rng.integers(1 << 30)))
    origin = (120, 120)
    ref = np.round(warp_bilinear(texture, 0, 0, origin=origin)).astype(np.uint8)
    pairs = []
    for _ in range(n):
        r = rng.uniform(limit_lo, limit_hi)
        a = rng.uniform(0, 2 * np.pi)
        s = np.array([r * np.cos(a), r * np.sin(a)])
        cur = np.round(warp_bilinear(texture, s[0], s[1], origin=origin)).astype(np.uint8)
        pairs.append((ref, cur, s))
    return pairs


def hard_scene(kind: str, seed: int) -> np.ndarray:
    """512 px periodic tile of a hard scene kind ("smooth", "shapes") or the grass photo."""
    if kind == "grass":
        from PIL import Image

        return np.asarray(Image.open(default_texture_path()).convert("L"), dtype=float)
    tile = procedural_texture(kind, 512, seed=seed)
    if kind == "smooth":  # low contrast: std 6 gray levels around 128
        tile = 128.0 + 6.0 * (tile - tile.mean()) / tile.std()
    return tile


def fourier_pairs(kind: str, n: int, limit: float, rng, per_scene: int = 6):
    """uint8 pairs of exact sub-pixel Fourier shifts up to `limit` px, a new scene (seed)
    every per_scene pairs (the grass photo is one scene)."""
    quantise = lambda a: np.clip(np.round(a), 0, 255).astype(np.uint8)
    pairs = []
    while len(pairs) < n:
        tile = hard_scene(kind, int(rng.integers(1 << 30)))
        ref = quantise(fourier_shift(tile, 0.0, 0.0, (N, N)))
        for _ in range(min(per_scene, n - len(pairs))):
            r = limit * np.sqrt(rng.uniform(0.0025, 1.0))
            a = rng.uniform(0, 2 * np.pi)
            s = np.array([r * np.cos(a), r * np.sin(a)])
            pairs.append((ref, quantise(fourier_shift(tile, s[0], s[1], (N, N))), s))
    return pairs


def hard_scene_summary(report: Report, pairs_per_kind: int, repeat: int, rng) -> None:
    """I2A accurate on the hard scenes beside the grass photo: median / max error (px), and
    the pre-issue-12 accurate mode (fine_prefilter=0, row_stride=2) in the same process, with the cost of
    translation() on prepared 400 x 400 pairs and of prepare() as new / old ratios."""
    engines = {"accurate": sh.I2A.accurate().core,
               "the earlier accurate mode (fine_prefilter=0, row_stride=2)":
                   sh.I2A.accurate(fine_prefilter=0, row_stride=2).core}
    kinds = {"grass photo (Fourier)": "grass", "smooth 1/f^4, std 6": "smooth",
             "shapes (sharp edges)": "shapes"}
    data = {label: fourier_pairs(kind, pairs_per_kind, 40.0, rng) for label, kind in kinds.items()}
    report.section("Hard scenes")
    report.text(f"Exact Fourier shifts up to 40 px, uint8, {pairs_per_kind} pairs per kind; error in px, "
                "median / max, of I2A accurate and of the earlier accurate mode, measured in the same process.")
    cost = {name: {"translation": np.inf, "prepare": np.inf, "frame": np.inf} for name in engines}
    rows = []
    for name, core in engines.items():
        row = [name]
        for pairs in data.values():
            prepared = [(core.prepare(a), core.prepare(b), s) for a, b, s in pairs]
            e = np.array([np.hypot(t.dx - s[0], t.dy - s[1])
                          for t, s in ((core.translation(a, b), s) for a, b, s in prepared)])
            row.append(f"{np.median(e):.4f} / {e.max():.4f}")
        rows.append(row)
    report.table(["I2A", *data], rows, align="l" + "r" * len(data))
    # cost: the engines take turns, min over repeats of the per-call CPU time
    pairs = data["grass photo (Fourier)"] + data["shapes (sharp edges)"]
    for _ in range(max(1, repeat)):
        for name, core in engines.items():
            prepared = [(core.prepare(a), core.prepare(b), s) for a, b, s in pairs]
            t0 = time.thread_time()
            for a, b, s in prepared:
                core.translation(a, b, s + 0.3)  # warm-started, as when tracking
            cost[name]["translation"] = min(cost[name]["translation"], (time.thread_time() - t0) / len(prepared))
            t0 = time.thread_time()
            for a, _, _ in pairs:
                core.prepare(a)
            cost[name]["prepare"] = min(cost[name]["prepare"], (time.thread_time() - t0) / len(pairs))
            # a tracking frame: prepare the new image, warm-started translation against the snapshot
            t0 = time.thread_time()
            for (a, _, _), (_, b, s) in zip(prepared, pairs):
                core.translation(a, core.prepare(b), s + 0.3)
            cost[name]["frame"] = min(cost[name]["frame"], (time.thread_time() - t0) / len(pairs))
    new, old = (cost[name] for name in engines)
    report.text("Cost, the minimum over repeats (the two take turns):")
    report.table(["step", "accurate (ms)", "earlier accurate mode (ms)", "ratio"],
                 [[label, f"{1e3 * new[key]:.3f}", f"{1e3 * old[key]:.3f}", f"{new[key] / old[key]:.2f}"]
                  for key, label in (("prepare", "prepare"), ("translation", "warm-started translation"),
                                     ("frame", "tracking frame (prepare + translation)"))], align="lrrr")


def methods():
    import cv2

    paper = sh.I2A.paper().core
    accurate = sh.I2A.accurate().core
    window = cv2.createHanningWindow((N, N), cv2.CV_32F)
    dis_fast = cv2.DISOpticalFlow_create(cv2.DISOPTICAL_FLOW_PRESET_FAST)
    dis_medium = cv2.DISOpticalFlow_create(cv2.DISOPTICAL_FLOW_PRESET_MEDIUM)

    def i2a(core):
        def run(a, b):
            t = core.translation(core.prepare(a), core.prepare(b))
            return t.dx, t.dy
        return run

    def phase(a, b):
        (dx, dy), _ = cv2.phaseCorrelate(a.astype(np.float32), b.astype(np.float32), window)
        return dx, dy

    def dis(engine):
        def run(a, b):
            flow = engine.calc(a, b, None)
            return float(np.median(flow[..., 0])), float(np.median(flow[..., 1]))
        return run

    return {
        "I2A paper": i2a(paper),
        "I2A accurate": i2a(accurate),
        "cv2.phaseCorrelate": phase,
        "cv2.DIS FAST": dis(dis_fast),
        "cv2.DIS MEDIUM": dis(dis_medium),
    }


def measure_all(runs, pairs, repeat):
    """Per method: median over pairs of the per-pair time (ms) and the errors (px). The
    methods take turns on each pair so that they share the machine's load; a pair's time is
    the minimum over repeats of the calling thread's CPU time (time.thread_time)."""
    times = {name: [] for name in runs}
    errors = {name: [] for name in runs}
    for a, b, truth in pairs:
        best = {name: np.inf for name in runs}
        for _ in range(repeat):
            for name, run in runs.items():
                t0 = time.thread_time()
                est = run(a, b)
                best[name] = min(best[name], time.thread_time() - t0)
                if _ == 0:
                    errors[name].append(np.hypot(est[0] - truth[0], est[1] - truth[1]))
        for name in runs:
            times[name].append(best[name])
    return {name: (1e3 * float(np.median(times[name])), np.asarray(errors[name])) for name in runs}


def tracking(renderer, camera, frames: int, repeat: int):
    """A drifting sequence against a snapshot, warm-started; ms per frame incl. prepare."""
    core = sh.I2A.accurate().core
    level = np.zeros(3)
    p0 = np.array([0.2, -0.3, -1.0])
    t = np.arange(frames) / 50.0
    path = np.c_[0.08 * np.sin(2.1 * t), 0.06 * np.sin(1.3 * t + 0.5) + 0.05 * t]  # m
    images = [renderer.render(p0 + np.r_[p, 0.0], level).copy() for p in path]
    s0 = p0 + np.r_[path[0], 0.0]  # the snapshot's pose
    g = np.array([[s0[0], s0[1], 0.0]])
    truths = [camera.project(g, p0 + np.r_[p, 0.0], level)[0] - camera.project(g, s0, level)[0]
              for p in path]
    best = np.inf
    for _ in range(repeat):
        snap = core.prepare(images[0])
        guess = np.zeros(2)
        errs = []
        t0 = time.thread_time()
        for image, truth in zip(images, truths):
            est = core.translation(snap, core.prepare(image), guess)
            guess = np.array([est.dx, est.dy])
            errs.append(np.hypot(est.dx - truth[0], est.dy - truth[1]))
        best = min(best, time.thread_time() - t0)
    return 1e3 * best / frames, np.asarray(errs), float(np.max(np.hypot(*np.asarray(truths).T)))


def _lock_ground(kind: str):
    if kind == "grass":
        return sh.Ground.default()
    t = procedural_texture(kind, 512, 3)
    t = (t - t.min()) / np.ptp(t) * 255.0
    return sh.Ground.from_image(t.astype(np.uint8), 0.002)


def lock_summary(report: Report, frames: int, repeat: int, jumps: int, rng) -> None:
    """The lock check's cost on the tracking path, and what becomes of jumps."""
    from snaphover import vision

    camera = sh.Camera(N, N)
    start, level = np.array([0.3, 0.2, -1.0]), np.zeros(3)
    renderer = sh.Renderer(camera, sh.Ground.default())
    i2a = sh.I2A.accurate()
    t = np.arange(frames) / 50.0
    path = np.c_[0.08 * np.sin(2.1 * t), 0.06 * np.sin(1.3 * t + 0.5) + 0.05 * t]
    prepared = [i2a.prepare(renderer.render(start + np.r_[p, 0.0], level)) for p in path]
    snap = prepared[0]

    def plain() -> float:
        guess, t0 = np.zeros(2), time.thread_time()
        for image in prepared:
            est = i2a.core.translation(snap, image, guess)
            guess = np.array([est.dx, est.dy])
        return (time.thread_time() - t0) / frames

    def checked() -> float:
        tracker = sh._core.SnapshotTracker(i2a.params, vision.LockParams(), False)
        tracker.capture(snap)
        t0 = time.thread_time()
        for image in prepared:
            tracker.match(image)
        return (time.thread_time() - t0) / frames

    a, b = np.inf, np.inf
    for _ in range(max(3, repeat)):   # the two take turns; min over repeats
        a = min(a, plain())
        b = min(b, checked())
    report.section("Lock check")
    report.text(f"Tracking {frames} rendered grass frames, prepared: warm translation {1e3 * a:.3f} ms, with the "
                f"check {1e3 * b:.3f} ms per frame: the check costs {1e3 * (b - a):.3f} ms ({b / a:.2f}x). "
                "Target: <= 0.05 ms.")

    def to_frame(r, d):
        north, east = sh.image_to_body(d[0], d[1], camera.focal_px, 1.0)
        return r.render(start + np.array([north, east, 0.0]), level)

    report.text(f"Jumps of 60-125 px after tracking (dropped frames), {jumps} per ground: how many were tracked, "
                "re-acquired, flagged lost, or WRONG (> 0.5 px off and marked valid), with the check on and off.")
    rows = []
    for kind in ("grass", "band", "brown"):
        r = sh.Renderer(camera, _lock_ground(kind))
        counts = {True: [0, 0, 0, 0], False: [0, 0, 0, 0]}
        for _ in range(jumps):
            d1 = rng.uniform(-20, 20, 2)
            angle, size = rng.uniform(0, 2 * np.pi), rng.uniform(60, 125)
            d2 = d1 + size * np.array([np.cos(angle), np.sin(angle)])
            reference, first, second = r.render(start, level), to_frame(r, d1), to_frame(r, d2)
            for enabled in (True, False):
                lock = vision.LockParams()
                lock.enabled = enabled
                snapshot = vision.Snapshot(sh.I2A.accurate(), lock=lock)
                snapshot.capture(reference)
                snapshot.displacement(first)
                shift = snapshot.displacement(second)
                state = snapshot.last_match.state
                if not shift.valid:
                    counts[enabled][2] += 1
                elif np.hypot(shift.dx - d2[0], shift.dy - d2[1]) > 0.5:
                    counts[enabled][3] += 1
                elif state == vision.LockState.reacquired:
                    counts[enabled][1] += 1
                else:
                    counts[enabled][0] += 1
        on, off = counts[True], counts[False]
        rows.append([kind, *on, *off])
    report.table(["ground", "on: tracked", "re-acquired", "lost", "WRONG", "off: tracked", "re-acquired", "lost",
                  "WRONG"], rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pairs", type=int, default=30, help="pairs per set")
    parser.add_argument("--repeat", type=int, default=5, help="timing repeats per pair (min)")
    parser.add_argument("--frames", type=int, default=150, help="tracking sequence length")
    parser.add_argument("--jumps", type=int, default=40, help="lock check: jumps per ground")
    parser.add_argument("--i2a-only", action="store_true",
                        help="only the hard-scene summary and I2A tracking (no OpenCV)")
    add_markdown_option(parser)
    args = parser.parse_args()
    report = Report("Benchmark: I2A against OpenCV")

    if args.i2a_only:
        rng = np.random.default_rng(2024)
        hard_scene_summary(report, args.pairs, args.repeat, rng)
        camera = sh.Camera(N, N)
        renderer = sh.Renderer(camera, sh.Ground.default())
        ms, errs, span = tracking(renderer, camera, args.frames, max(1, args.repeat // 2))
        report.section("Tracking")
        report.text(f"I2A accurate, tracking: {ms:.3f} ms per frame incl. prepare, {args.frames} rendered "
                    f"frames drifting up to {span:.1f} px, rms {np.sqrt(np.mean(errs ** 2)):.4f} px, "
                    f"max {np.max(errs):.4f} px.")
        lock_summary(report, args.frames, args.repeat, args.jumps, rng)
        report.write(args.markdown, options_note(parser, args))
        return

    import cv2

    cv2.setNumThreads(1)
    rng = np.random.default_rng(2024)
    small, camera, renderer = rendered_pairs(args.pairs, 0.2, 16.0, rng)
    phase = methods()["cv2.phaseCorrelate"]
    phase(*small[0][:2])
    before = measure_all({"phase": phase}, small, args.repeat)["phase"][0]
    mxcsr = flush_denormals()
    large, _, _ = rendered_pairs(args.pairs, 16.0, 70.0, rng)
    sets = {
        "grass render <=16": small,
        "grass render 16-70": large,
        "pink <=16": warped_pairs("pink", args.pairs, 0.2, 16.0, rng),
        "blobs <=16": warped_pairs("blobs", args.pairs, 0.2, 16.0, rng),
        "blobs 16-70": warped_pairs("blobs", args.pairs, 16.0, 70.0, rng),
        "smooth 1/f^4 <=40": fourier_pairs("smooth", args.pairs, 40.0, rng),
        "shapes <=40": fourier_pairs("shapes", args.pairs, 40.0, rng),
    }
    report.section("Speed and accuracy")
    report.text(f"OpenCV {cv2.__version__}, 1 thread, MXCSR = {mxcsr:#06x} (FTZ+DAZ); {args.pairs} pairs per set, "
                f"{N} x {N}, the minimum of {args.repeat} runs per pair, one core of {cpu_model()} "
                f"(phaseCorrelate before FTZ/DAZ was set: {before:.3f} ms a pair on the first set). "
                "`ms/pair`: the median over the sets of each set's median; the speed ratio is against "
                "phaseCorrelate; each set's error in px, rms / max. Targets for I2A accurate: <= 1 ms, >= 4x "
                "faster than phaseCorrelate; tracking <= 0.6 ms a frame.")
    runs = methods()
    for run in runs.values():
        run(*small[0][:2])  # warm-up (allocations, DIS buffers)
    per_set = {s: measure_all(runs, pairs, args.repeat) for s, pairs in sets.items()}
    results = {name: {s: per_set[s][name] for s in sets} for name in runs}

    base = np.median([results["cv2.phaseCorrelate"][s][0] for s in sets])
    rows = []
    for name, per_set in results.items():
        ms = float(np.median([per_set[s][0] for s in sets]))
        row = [name, f"{ms:.3f}", f"{base / ms:.1f}x"]
        for s in sets:
            e = per_set[s][1]
            row.append(f"{np.sqrt(np.mean(e ** 2)):.4f} / {np.max(e):.4f}")
        rows.append(row)
    report.table(["method", "ms/pair", "vs phaseCorr", *sets], rows)
    ms, errs, span = tracking(renderer, camera, args.frames, max(1, args.repeat // 2))
    report.text(f"I2A accurate, tracking: {ms:.3f} ms a frame incl. prepare ({base / ms:.1f}x phaseCorrelate's "
                f"pair), {args.frames} rendered frames drifting up to {span:.1f} px from the snapshot, warm-started: "
                f"rms {np.sqrt(np.mean(errs ** 2)):.4f} px, max {np.max(errs):.4f} px.")
    hard_scene_summary(report, args.pairs, args.repeat, rng)
    lock_summary(report, args.frames, args.repeat, args.jumps, rng)
    report.write(args.markdown, options_note(parser, args))

if __name__ == "__main__":
    main()
