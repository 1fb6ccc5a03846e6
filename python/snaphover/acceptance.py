"""What the simulator must deliver: the acceptance bounds on the paper's experiments, one home
for each number (read by ``scripts/paper_table.py``, the tests and the notebooks).

In W20 = 5 m/s gusts, over seeds 0-9, every run completes and:

* 2D snapshot: the snapshot estimate within :data:`~snaphover.acceptance.SNAPSHOT_RMS_2D` (m, rms
  over the frames after the snapshot) of the truth, and the vehicle within
  :data:`~snaphover.acceptance.HOLD` (m) of the snapshot point after it is taken;
* 3D snapshot: the height estimate within :data:`~snaphover.acceptance.HEIGHT_RMS_3D` (m, rms) of
  the truth;
* take-off: the height estimate at the snapshot within
  :data:`~snaphover.acceptance.TAKEOFF_HEIGHT_ERROR` (a fraction of the true height).

In calm air the 2D run reproduces the paper's numbers: its speed at 1 s below
:data:`~snaphover.acceptance.CALM_SPEED_AT_1S` (m/s, from 2 m/s), its height range over the run
at most :data:`~snaphover.acceptance.CALM_HEIGHT_RANGE` (m) and after the snapshot at most
:data:`~snaphover.acceptance.CALM_HEIGHT_RANGE_AFTER` (m), its heading range below
:data:`~snaphover.acceptance.CALM_HEADING_RANGE_DEG` (deg). See :ref:`model-acceptance`.
"""
from __future__ import annotations

__all__ = ["HOLD", "SNAPSHOT_RMS_2D", "HEIGHT_RMS_3D", "TAKEOFF_HEIGHT_ERROR", "CALM_SPEED_AT_1S",
           "CALM_HEIGHT_RANGE", "CALM_HEIGHT_RANGE_AFTER", "CALM_HEADING_RANGE_DEG"]

HOLD = 0.08                    #: m, largest distance from the snapshot point after the snapshot
SNAPSHOT_RMS_2D = 0.01         #: m, rms error of the 2D snapshot position estimate
HEIGHT_RMS_3D = 0.02           #: m, rms error of the 3D height estimate
TAKEOFF_HEIGHT_ERROR = 0.10    #: fraction of the true height, take-off estimate at the snapshot
CALM_SPEED_AT_1S = 1.0         #: m/s (strictly below), calm 2D run at t = 1 s
CALM_HEIGHT_RANGE = 0.10       #: m, calm 2D run, whole run
CALM_HEIGHT_RANGE_AFTER = 0.02  #: m, calm 2D run, after the snapshot
CALM_HEADING_RANGE_DEG = 4.0   #: deg (strictly below), calm 2D run
