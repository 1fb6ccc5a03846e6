"""Checks shared by the closed-loop tests of the loop's loom (imported by the test modules)."""
from __future__ import annotations

import numpy as np


def check_loom_follows_the_true_loom(result, scale_tolerance: float = 0.1) -> None:
    """The loop's measured loom against the truth, frame by frame.

    Truth per frame interval: ``1 - h_{k-1} / h_k`` of the camera's height (the loom of the
    paper's eq 9, > 0 climbing; the telemetry's loom is per second). Three independent
    properties of a measurement of that signal, none taken from a run:

    - scale: the least-squares slope of measured on true is 1 within ``scale_tolerance`` (eq 9
      is unbiased on the exact flow of a level camera; a tilted camera moving sideways biases
      it by a few per cent near the ground);
    - timing: measured and true correlate best with no lag (a frame late or early correlates
      less);
    - fidelity: the error's rms is under a quarter of the true loom's, i.e. the measurement
      explains at least ~94 % of the signal's power.

    Catches a loom of the wrong sign or scale (a pyramid level's pixels taken for source
    pixels would scale it), a frame lag, or a loom that is mostly noise.
    """
    hc = -result.camera_position[:, 2]
    true = 1.0 - hc[:-1] / hc[1:]
    loom = result.loom[1:] / result.config["frame_rate"]
    assert np.isfinite(loom).all()
    slope = float(np.dot(true, loom) / np.dot(true, true))
    assert abs(slope - 1.0) < scale_tolerance, f"loom scale {slope:.3f}"

    def correlation(lag: int) -> float:
        if lag > 0:
            return float(np.corrcoef(loom[lag:], true[:-lag])[0, 1])
        if lag < 0:
            return float(np.corrcoef(loom[:lag], true[-lag:])[0, 1])
        return float(np.corrcoef(loom, true)[0, 1])

    at_zero = correlation(0)
    assert at_zero > max(correlation(-1), correlation(1)), "the loom correlates better with a frame of lag"
    relative_rms = float(np.sqrt(np.mean((loom - true) ** 2) / np.mean(true**2)))
    assert relative_rms < 0.25, f"loom error rms {relative_rms:.3f} of the true loom's"
