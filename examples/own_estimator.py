"""Your own estimator in the loop: the 2D snapshot scenario with ``horizontal_source="external"``.

The built-in vision front end still measures every frame (``obs.vision``: the frame-to-frame
flow and the displacement since the snapshot, in px); the estimator below turns those pixels
into the NED position and velocity the outer loop flies on, in place of the built-in estimation:
smoothed flow velocity, the snapshot displacement as the position, and dead reckoning on the
velocity in frames without a valid snapshot match.

    python3 examples/own_estimator.py
"""
from __future__ import annotations

from typing import Optional

import numpy as np
import numpy.typing as npt

import snaphover as sh

Vector = npt.NDArray[np.float64]


class PixelEstimator:
    """Position (m, NED, from the snapshot point) and velocity (m/s) from the vision's pixels."""

    def __init__(self, focal_px: float, height: float, frame_rate: float, smoothing: float = 0.3) -> None:
        self.focal_px, self.height, self.dt = focal_px, height, 1.0 / frame_rate
        self.smoothing = smoothing  # weight of each frame's flow velocity
        self.velocity: Optional[Vector] = None
        self.position: Optional[Vector] = None

    def _to_ned(self, px: Vector, yaw: float) -> Vector:
        north, east = sh.vision.image_to_ned(float(px[0]), float(px[1]), self.focal_px, self.height, yaw)
        return np.array([north, east], dtype=np.float64)

    def update(self, obs: sh.FrameObservation) -> None:
        yaw = float(obs.imu["attitude"][0][2])  # the frame's heading, from the attitude sensor
        vision = obs.vision
        if vision.flow_valid:
            flow_velocity = self._to_ned(vision.flow_px, yaw) / self.dt
            if self.velocity is None:
                self.velocity = flow_velocity
            self.velocity = self.velocity + self.smoothing * (flow_velocity - self.velocity)
        if vision.snapshot_valid:
            self.position = self._to_ned(vision.snapshot_px, yaw)
        elif self.position is not None and self.velocity is not None:
            self.position = self.position + self.velocity * self.dt  # until the next match


def main() -> None:
    scenario = sh.scenarios.snapshot_2d(seed=0, horizontal_source="external")
    loop = scenario.build()
    estimator = PixelEstimator(loop.focal_px, loop.config.assumed_height, loop.config.frame_rate)
    estimates = []
    while not loop.finished:
        obs = loop.step_frame()
        estimator.update(obs)
        # A part given as None keeps its last value (no position before the snapshot).
        loop.set_estimate(position_ne=estimator.position, velocity_ne=estimator.velocity)
        estimates.append(estimator.position if estimator.position is not None else np.full(2, np.nan))
    result = scenario.result(loop)
    k = result.snapshot_index()
    if k is None:
        raise SystemExit(f"{result.status}: no snapshot was taken")
    error = np.hypot(*(np.array(estimates)[k:] - result.snapshot_truth()[k:]).T)
    summary = result.summary()
    print(f"{scenario.name}, seed {scenario.seed}: {result.status}, {len(result.t)} frames")
    print(f"  largest distance from the snapshot point: {100 * summary['max_distance_from_snapshot']:.2f} cm")
    print(f"  position estimate error after the snapshot: {100 * float(np.sqrt(np.nanmean(error**2))):.2f} cm rms")


if __name__ == "__main__":
    main()
