"""Oil held in a piston ring groove, behind and beside its ring (issue 24).

The groove's oil lies on its two flanks (per unit circumference, uniform around the
bore: the ring's motion and the gas spread it), each flank in two parts: the clearance
the ring covers (its radial width inside the groove, L, at the axial clearance s:
s = c - lift above the ring, s = lift below), and the back between the ring's inner face
and the groove's root (B = D - L deep, the groove's whole width W across), whose root
wall joins the two flanks.  A part's layer is its volume over its length.

What moves it, per step, in this order:

* oil coming in: what the land above releases into the groove enters the upper
  clearance, what the gas carries in from the land below over the ring's lower flank
  the lower one;
* inertia (seed 000 Eq. 11, the film on a wall parallel to the motion): the backs'
  layers cross from one flank to the other along the root wall at q = |a_p| t^3 / (3 nu),
  toward the crown when the piston decelerates toward TDC (a_p > 0); integrated exactly
  for the step's a_p (dV/dt = -K V^3);
* ring pumping (the squeeze of the flank clearance; seed 001: "oil is squeezed out of
  the ring side faces"): a clearance holds at most s L; as the ring closes it, the oil
  beyond that is squeezed out, half over the flank's outer edge onto the land and half
  into the back (a closing parallel gap with both ends at one pressure splits its flow
  at mid-length); oil beyond it while the ring does not close it runs on into the back;
* the gas through a flank clearance drags the oil by seed 000 Eq. 15 (beta = t / H, held
  at BETA_MAX as on the lands): gas leaving the groove takes the clearance's oil onto
  the land (H = s plus the seated flank's residual gap, RESIDUAL_GAP) and the back's
  into the clearance (H = W); gas coming in takes the clearance's oil into the back;
  backward Euler in the step (monotone, the layers stay >= 0), mass exact;
* drain holes in the root (the oil control ring's groove): the gas out through them drags
  the backs' layers along the root (Eq. 15, H = W) and out;
* a groove whose oil fills its free volume (the groove's section less the ring's) pushes
  the excess out through both clearances, half each way.

Not modelled: oil dripping across the back under inertia (thick layers, a faster route
than the root wall), suction into an opening clearance, the ring's own flank films apart
from the layers, the groove's circumferential variation.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from . import anderson
from .land_kernel import shear_factor  # Eq. 15, beta held at land_kernel.BETA_CAP

UP, DOWN = 0, 1
#: gas channel of a seated flank [m]: the flank gap at zero contact pressure (seed 001
#: Eq. 3's equivalent gap height; GasNetwork's residual_gap), so that a film in a closed
#: clearance is not dragged as if it filled a channel of no depth
RESIDUAL_GAP = 0.25e-6
#: the layers: each flank's clearance (under or over the ring) and back
UP_GAP, UP_BACK, DOWN_GAP, DOWN_BACK = range(4)
#: the accumulated volumes per circumference [m^2]: supplied, pumped out over the upper
#: flank, blown out over it, pumped out over the lower flank, blown out over it, drained
#: through the root (the oil control ring groove's drain holes)
SUPPLIED, PUMPED_UP, BLOWN_UP, PUMPED_DOWN, BLOWN_DOWN, DRAINED = range(6)
OUT = (PUMPED_UP, BLOWN_UP, PUMPED_DOWN, BLOWN_DOWN, DRAINED)


@dataclass(frozen=True)
class Groove:
    """A ring groove [m]: axial width, radial depth of its flanks, the ring's radial
    length inside it (covered flank), the ring's axial clearance, the circumference."""

    width: float
    depth: float
    covered: float
    clearance: float
    circumference: float

    def __post_init__(self):
        if not 0.0 < self.clearance < self.width:
            raise ValueError(f"axial clearance {self.clearance:g} m must lie in (0, groove width "
                             f"{self.width:g} m)")
        if not 0.0 < self.covered < self.depth:
            raise ValueError(f"the ring's radial length in the groove {self.covered:g} m must lie "
                             f"in (0, groove depth {self.depth:g} m)")

    @property
    def back(self) -> float:
        """Radial depth of the back, the ring's inner face to the root [m]."""
        return self.depth - self.covered

    @property
    def free(self) -> float:
        """Free volume per circumference [m^2]: the groove's section less the ring's."""
        return self.width * self.depth - (self.width - self.clearance) * self.covered


@dataclass(frozen=True)
class GrooveDrive:
    """One step's drive: piston acceleration a_p [m/s^2] (+ toward the crankcase), the
    ring's lift at the step [m], oil coming into the upper and lower layers [m^2/s per
    circumference], gas volume flow per circumference leaving over the upper flank onto
    the land above and over the lower flank onto the land below [m^2/s] (negative: into
    the groove), gas over oil viscosity [-], oil kinematic viscosity [m^2/s], gas volume
    flow per circumference out through drain holes in the root [m^2/s]."""

    a_p: float
    lift: float
    q_in: tuple
    q_gas_out: tuple
    mu_ratio: float
    nu_oil: float
    q_drain: float = 0.0


@dataclass
class GrooveState:
    oil: np.ndarray  # (4,) UP_GAP, UP_BACK, DOWN_GAP, DOWN_BACK [m^2 per circumference]
    lift: float  # the ring's lift the last step ended at [m]
    moved: np.ndarray = field(default_factory=lambda: np.zeros(6))  # see SUPPLIED ...
    settled: float = 0.0  # oil the settles put in [m^2 per circumference]

    def copy(self) -> "GrooveState":
        return GrooveState(self.oil.copy(), self.lift, self.moved.copy(), self.settled)


def initial_state(lift: float = 0.0) -> GrooveState:
    return GrooveState(np.zeros(4), float(lift))


def _inertia(g: Groove, oil, a_p: float, nu: float, dt: float):
    """Eq. 11 along the root wall: the source back's layer V decays as dV/dt = -K V^3 with
    K = |a_p| / (3 nu B^3) (t = V / B), exactly V / sqrt(1 + 2 K V^2 dt)."""
    src, dst = (DOWN_BACK, UP_BACK) if a_p > 0.0 else (UP_BACK, DOWN_BACK)
    v = oil[src]
    if v <= 0.0 or a_p == 0.0:
        return
    k = abs(a_p) / (3.0 * nu * g.back ** 3)
    left = v / math.sqrt(1.0 + 2.0 * k * v * v * dt)
    oil[src], oil[dst] = left, oil[dst] + (v - left)


def dragged(v: float, length: float, H: float, q_gas: float, mu_ratio: float, dt: float) -> float:
    """Oil the gas at q_gas [m^2/s] drags in dt out of a layer V [m^2] over ``length``
    along a channel H deep (Eq. 15, beta = (V / length) / H held at BETA_CAP; backward
    Euler: the V left solves V_left = V - dt q(V_left))."""
    if q_gas <= 0.0 or v <= 0.0:
        return 0.0

    def rate(x):
        if x <= 0.0:
            return 0.0
        t = x / length
        return float(shear_factor(t, H, mu_ratio)) * q_gas if H > 0.0 else float(
            shear_factor(1.0, 1.0, mu_ratio)) * q_gas

    left = brentq(lambda x: x - v + dt * rate(x), 0.0, v, xtol=1e-15 * v, rtol=1e-13)
    return v - left


def _flank(g: Groove, oil, gap: int, back: int, s0: float, s1: float, q_out: float,
           mu_ratio: float, dt: float):
    """One flank's clearance and back: the squeeze, then the gas (q_out > 0 leaving the
    groove over it); returns (pumped, blown) out onto the land [m^2]."""
    pumped = 0.0
    extra = oil[gap] - max(s1, 0.0) * g.covered
    if extra > 0.0:  # beyond what the clearance holds: squeezed half out, else on inward
        pumped = 0.5 * extra if s1 < s0 else 0.0
        oil[gap] -= extra
        oil[back] += extra - pumped
    blown = 0.0
    H = max(s1, 0.0) + RESIDUAL_GAP  # the gas passes a seated flank through its roughness
    if q_out > 0.0:
        blown = dragged(oil[gap], g.covered, H, q_out, mu_ratio, dt)
        oil[gap] -= blown
        fed = dragged(oil[back], g.back, g.width, q_out, mu_ratio, dt)
        oil[back] -= fed
        oil[gap] += fed
    elif q_out < 0.0:
        inward = dragged(oil[gap], g.covered, H, -q_out, mu_ratio, dt)
        oil[gap] -= inward
        oil[back] += inward
    return pumped, blown


def step(g: Groove, st: GrooveState, d: GrooveDrive, dt: float) -> GrooveState:
    """The groove's oil after dt [s] under the drive d (see the module)."""
    if not 0.0 <= d.lift <= g.clearance * (1.0 + 1e-9):
        raise ValueError(f"lift {d.lift:g} m outside [0, {g.clearance:g}] m")
    lift = min(d.lift, g.clearance)
    moved = st.moved.copy()
    oil = st.oil.copy()
    q_in = np.asarray(d.q_in, dtype=float)  # >= 0 but for round-off, booked as it is
    oil[UP_GAP] += q_in[UP] * dt
    oil[DOWN_GAP] += q_in[DOWN] * dt
    moved[SUPPLIED] += float(q_in.sum()) * dt
    _inertia(g, oil, d.a_p, d.nu_oil, dt)
    for side, gap, back, pumped, blown in ((UP, UP_GAP, UP_BACK, PUMPED_UP, BLOWN_UP),
                                           (DOWN, DOWN_GAP, DOWN_BACK, PUMPED_DOWN, BLOWN_DOWN)):
        s0, s1 = (g.clearance - st.lift, g.clearance - lift) if side == UP else (st.lift, lift)
        p, b = _flank(g, oil, gap, back, s0, s1, d.q_gas_out[side], d.mu_ratio, dt)
        moved[pumped] += p
        moved[blown] += b
    if d.q_drain > 0.0:  # gas out through the root's holes drags the backs' oil along it
        for back in (UP_BACK, DOWN_BACK):
            drained = dragged(oil[back], g.back, g.width, d.q_drain, d.mu_ratio, dt)
            oil[back] -= drained
            moved[DRAINED] += drained
    extra = float(oil.sum()) - g.free
    if extra > 0.0:  # a full groove: out through both clearances, half each way
        oil -= extra * oil / oil.sum()
        moved[PUMPED_UP] += 0.5 * extra
        moved[PUMPED_DOWN] += 0.5 * extra
    return GrooveState(np.maximum(oil, 0.0), lift, moved, st.settled)


def balance(st: GrooveState) -> float:
    """Held + out - supplied - settled [m^2 per circumference] (zero to round-off)."""
    return float(st.oil.sum() + st.moved[list(OUT)].sum() - st.moved[SUPPLIED] - st.settled)


@dataclass
class SettleReport:
    oil: np.ndarray
    cycles: int
    converged: bool
    change: float


def settle(g: Groove, st: GrooveState, drives, dts, tol: float, floor: float = 0.0,
           max_cycles: int = 5000) -> SettleReport:
    """The layers one cycle of ``drives`` (steps ``dts``, the ring starting where the
    cycle ends) leaves as it found them: the cycle changes the groove's oil by at most
    ``tol`` of the cycle's supply (of the oil held only where that supply is below
    round-off of it, 1e-12: a groove holding a hundred cycles' supply, judged by what
    it held, stopped while it still filled or drained by a tenth of the supply a cycle),
    plus ``floor`` [m^2/s per circumference] over the cycle.  Exact cycle maps,
    Anderson-mixed (:mod:`.anderson`).

    The floor: groove 1 at the seed 004 full load got some 4e-14 kg a cycle (2 ug/h),
    and after 5000 mixed cycles its oil still changed by 4 % of that (0.1 ug/h)."""
    supplied = float(sum(sum(d.q_in) * dt for d, dt in zip(drives, dts)))
    below = floor * float(sum(dts))  # [m^2 per circumference] over the cycle

    def cycle(x):
        s = GrooveState(x.copy(), drives[-1].lift)
        for d, dt in zip(drives, dts):
            s = step(g, s, d, dt)
        return s.oil

    x = st.oil.copy()
    xs, gs, change = [], [], math.inf
    for n in range(1, max_cycles + 1):
        y = cycle(x)
        scale = max(supplied, 1e-12 * float(x.sum()), 1e-300)
        change = float(np.abs(y - x).sum())
        if change <= tol * scale + below:
            return SettleReport(y, n, True, change / scale)
        xs.append(x), gs.append(y)
        xs, gs = xs[-6:], gs[-6:]
        x = anderson.mix(xs, gs)
        if x is None or np.any(x < 0.0):
            x = y
    return SettleReport(x, max_cycles, False, change / scale)
