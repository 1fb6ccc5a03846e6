"""ITAE gain tuning of the cascaded attitude/position PIDs with Nelder–Mead (paper Fig 3).

For one horizontal channel the closed loop is built from the linear hover model of paper
eq 7/8, state ``[velocity, rate, angle, flapping]`` with the cyclic as input,

* ``"lateral"``:      ``[v, p, phi, b]``,   roll PID (inner) + ``y`` PID (outer),
* ``"longitudinal"``: ``[u, q, theta, a]``, pitch PID (inner) + ``x`` PID (outer),

plus the position (the integral of the velocity), the servo lag ``1/(tau_a s + 1)`` and the
transport delay ``Td``. It is simulated in discrete time exactly as the C++ closed loop runs
it: plant and servo lag discretised exactly (zero-order hold) at the dynamics step ``dt``
(1 kHz), the delay as a shift register of ``round(Td/dt)`` samples, the inner PID every
step, the outer PID every ``outer_period`` (the camera frame, 20 ms) with its output held,
and both PIDs following the law of ``cpp/control/pid.hpp`` line for line (measured rate as
the D input, backward-Euler derivative filter, integral updated before the output). The
output limits and anti-windup clamps are not modelled: a unit step at the tuned gains stays
well inside them (the result reports the peak commands so you can check).

Because the loop is linear and periodic with the outer period ``T``, its state at the outer
instants obeys ``X[m+1] = Phi X[m] + gamma r``. The step response is computed by iterating
that lifted map (one 51-state matrix-vector product per 20 ms), so one evaluation takes a
few milliseconds. The ``closed_loop_poles`` of a :class:`~snaphover.tuning.search.TuningResult` are the exact continuous-time
equivalents ``s = ln(z)/T`` of the non-zero eigenvalues ``z`` of ``Phi`` (no Padé
approximation is involved: the delay is part of the discrete state); the loop is stable
iff every ``Re s < 0``.

The cost is ``ITAE = sum_k t_k |1 - y_k| dt`` over a finite horizon (default 10 s) for a
unit position step, minimised over the logarithms of the six gains with
``scipy.optimize.minimize(method="Nelder-Mead")``; an unstable candidate costs
``1e3 + 1e3 * max Re s`` (large, but still sloped towards stability).

Two choices beyond the paper, both adjustable:

* ``min_damping`` (default 0.3): a stable candidate whose least-damped closed-loop pole has
  damping ratio ``zeta < min_damping`` pays ``10 (min_damping - zeta)`` on top of its ITAE.
  Pure ITAE of the position happily accepts attitude modes at ~20 rad/s with zeta ~ 0.1,
  which the position barely shows but which ring in turbulence; ``min_damping=0`` gives the
  paper's pure criterion.
* ``bounds`` (default :data:`~snaphover.tuning.channels.DEFAULT_BOUNDS`): box bounds on each gain. The integral gains
  have floors (inner 0.05, outer 0.01): on a disturbance-free step ITAE drives them to zero,
  and the shipped controller keeps some integral action for trim errors and steady wind. The
  height kp is capped at 150 (rad/s)/m (see DEFAULT_BOUNDS for why).

The height and yaw loops (``channel="height"`` / ``"yaw"``) are single PIDs at the dynamics
rate on the model's ``[w, Omega]`` resp. ``[r, Y_tr]`` blocks (the paper gives no model for
them); their tuned gains are only their ``inner_*`` gains.

The package, by concern: :mod:`.channels` (which PIDs a channel tunes, starting gains, bounds),
:mod:`.plants` (the linear plant: the model's linearisation, or the paper's on request),
:mod:`.loop` (the lifted discrete loop), :mod:`.objectives` (ITAE, damping floor, the nonlinear
evaluation) and :mod:`.search` (Nelder-Mead and its result); :mod:`.simulation`
(:func:`~snaphover.tuning.simulation.tune_scenario`) tunes any settings on the whole vision-in-the-loop simulation, each
candidate a sweep over the same seeds.
"""
from __future__ import annotations

from .channels import (
                       ALL_CHANNELS,
                       BOUND_REASONS,
                       CHANNELS,
                       DEFAULT_BOUNDS,
                       GAIN_ORDER,
                       INITIAL_GAINS,
                       SINGLE_CHANNELS,
                       gain_names,
                       pid_names,
)
from .loop import DISTURBANCE, OBJECTIVES, LoopSpec, loop_spec, pid_rows
from .objectives import (
                       DAMPING_PENALTY,
                       NONLINEAR_STEP,
                       UNSTABLE_COST,
                       damping_ratios,
                       itae,
                       itae_cost,
                       nonlinear_step_response,
)
from .plants import channel_model
from .search import TuningResult, bounds_that_bind, tune_itae
from .simulation import ScenarioTuningResult, score_table, tune_scenario

__all__ = [
    "ALL_CHANNELS", "BOUND_REASONS", "CHANNELS", "DEFAULT_BOUNDS", "GAIN_ORDER", "INITIAL_GAINS", "SINGLE_CHANNELS",
    "gain_names", "pid_names",
    "DISTURBANCE", "OBJECTIVES", "LoopSpec", "loop_spec", "pid_rows",
    "DAMPING_PENALTY", "NONLINEAR_STEP", "UNSTABLE_COST", "damping_ratios", "itae", "itae_cost",
    "nonlinear_step_response",
    "channel_model",
    "TuningResult", "bounds_that_bind", "tune_itae",
    "ScenarioTuningResult", "score_table", "tune_scenario",
]
