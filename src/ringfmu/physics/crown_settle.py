"""The periodic state of the crown land's oil under a repeating engine cycle.

The film on the crown land fills over many cycles (its oil's residence time), while each
cycle moves it up and down the land.  The periodic state is the fixed point of the exact
cycle map (one cycle of :func:`.crown_land.run` over the recorded drives), reached by
exact cycles, compiled as one call each, accelerated by Anderson mixing of the last few
cycle maps (:mod:`.anderson`): a mixed state with a negative mass is dropped for the
plain cycle's, and where the mixing stalls (STALL cycles without a new least change) the
plain cycles take over.  The answer is a fixed point of the exact map, which conserves
mass to round-off, so the periodic state's rates balance the supply as in a stepped run.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import anderson
from . import crown_land as cl

MAX_CYCLES = 20000
#: cycles without a new least change after which the plain cycles take over from the
#: mixing: where the map is not smooth (a film that dries and wets again each cycle)
#: the mixing's extrapolations stall, and the plain cycles of a land that empties each
#: cycle repeat at once
STALL = 200
#: cycle maps Anderson's mixing combines
DEPTH = 5


@dataclass
class SettleReport:
    state: cl.CrownState
    cycles: int
    converged: bool
    change: float  # the last cycle's: the larger of net / supply and sum |change| / through


def _vector(state: cl.CrownState, dy: float) -> np.ndarray:
    """The held oil per circumference [kg/m]: the cells' and the bead's."""
    return np.concatenate([(state.m * dy).ravel(), state.rim])


def _state(x: np.ndarray, like: cl.CrownState, dy: float) -> cl.CrownState:
    n = like.m.size
    new = like.copy()
    new.m, new.rim = x[:n].reshape(like.m.shape) / dy, x[n:].copy()
    return new


def settle(land: cl.CrownLand, state: cl.CrownState, drives, dts, tol: float,
           max_cycles: int = MAX_CYCLES) -> SettleReport:
    """The film that one cycle of ``drives`` (steps ``dts``) leaves as it found it: the
    cycle changes the land's oil by at most ``tol`` of the cycle's supply, and the film
    by at most ``tol`` of the oil through the land (sum |change| over the supply, or the
    film itself where that is more; a land the step empties stays judged by its supply).
    A land that holds many cycles' supply passed the second test alone while still
    filling by 0.4 % of its supply a cycle (the seed 000 diesel's crown land in a sweep)."""
    rows = np.array([cl.step_row(land, d, dt) for d, dt in zip(drives, dts)])
    dy = land.dy
    supplied = float(sum(d.supply * dt for d, dt in zip(drives, dts))) / land.circumference
    x = _vector(state, dy)
    xs, gs = [], []  # iterates and their cycle maps
    change, least, since = np.inf, np.inf, 0
    for cycle in range(1, max_cycles + 1):
        g = _vector(cl.run(land, _state(x, state, dy), rows), dy)
        f = g - x
        net = abs(float(f.sum())) / supplied if supplied > 0.0 else 0.0
        change = max(net, float(np.abs(f).sum()) / max(supplied, float(x.sum()), 1e-300))
        if change <= tol:
            return SettleReport(_state(g, state, dy), cycle, True, change)
        least, since = (change, cycle) if change < least else (least, since)
        xs.append(x), gs.append(g)
        xs, gs = xs[-DEPTH - 1:], gs[-DEPTH - 1:]
        x = anderson.mix(xs, gs) if cycle - since < STALL else None
        if x is None or np.any(x < 0.0):
            x = g
    return SettleReport(_state(x, state, dy), max_cycles, False, change)

