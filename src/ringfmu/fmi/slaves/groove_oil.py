"""FirstGroove, SecondGroove and ThirdGroove units: the oil held in each ring's groove,
behind and beside the ring.

Physics: :mod:`ringfmu.physics.groove_oil` (the layers in the flank clearances and the
back; inertia along the root wall, seed 000 Eq. 11; ring pumping, the squeeze of the
flank clearances; the gas through them dragging the oil, seed 000 Eq. 15; groove 3's
drain holes), its periodic state by Anderson-mixed exact cycles.

Groove 2 sits on the path past the second ring (issue 24; seed 000 §5: at throttled
load oil reaches the top ring "passing the second ring groove"): the second land
releases oil into it over the ring's upper flank (OilTransport ``mdot_release_groove2``),
the gas leaving the third land over the ring's lower flank carries oil into it (ThirdLand
``mdot_up_groove2``); it gives oil back onto the second land's foot (OilTransport
``mdot_from_groove2``) and onto the third land's top (ThirdLand ``mdot_from_groove2``).

Groove 1 takes what the gas blows down over the top ring from the crown land (CrownLand
``mdot_returned``) and gives it back onto the crown land's foot (CrownLand
``mdot_from_groove1``) or onto the second land's top row (OilTransport
``mdot_from_groove1``); nothing comes into it from below (the second land's upper flank is
a wall but at the top ring gap, seed 000).

Groove 3 takes what the third land releases into it (ThirdLand ``mdot_release_groove3``)
and gives back onto the third land's foot what the oil control ring pumps and the gas
drags up (ThirdLand ``mdot_from_groove3``, issue 24: "pumping from groove 3"); the rest
leaves to the crankcase, under the ring and through the drain holes in its root.

Defaults: the grooves and rings of the GasNetwork unit, SAE 10W40 at the lands'
temperatures around them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...physics import groove_oil as go
from ...physics import oil as oil_props
from ...physics.gas import R_AIR
from ...physics.land_cfd import gas_viscosity
from ..interface import FmiError, input_, output, parameter
from ..slave import RingSlave
from . import last_cycle
from .crank_kinematics import BORE
from .oil_params import OIL, make_oil, oil_problems

_FLOW = dict(display_unit="g/h", min=-10.0, max=10.0)
#: oil in from the lands: their releases may come out of round-off a hair below zero
_OIL_IN = dict(display_unit="g/h", min=-1e-15, max=10.0)
_MM = dict(display_unit="mm", min=1e-5, max=0.05)


@dataclass(frozen=True)
class GrooveRole:
    """Groove k: its ring's and groove's defaults (groove width, depth, ring height and
    width, the land clearance above [m], the oil's temperature [K]), what lies below the
    ring (``below``: the land k + 1's unit, or the crankcase) and whether drain holes in
    the root take oil out."""

    k: int
    defaults: tuple
    below: str
    drain: bool = False
    #: the gas leaving the land below over the ring's lower flank carries its oil in
    carried_up: bool = True

    @property
    def to_below(self) -> str:
        return f"land{self.k + 1}" if self.below != "crankcase" else "crankcase"

    @property
    def from_below(self) -> bool:
        return self.below != "crankcase" and self.carried_up


#: groove 1: the second land's upper flank is a wall but at the top ring gap (seed 000),
#: so nothing comes up into it from below
FIRST = GrooveRole(1, (2.7e-3, 4.0e-3, 2.5e-3, 3.4e-3, 0.35e-3, 490.0), "OilTransport",
                   carried_up=False)
SECOND = GrooveRole(2, (2.3e-3, 4.0e-3, 2.0e-3, 3.4e-3, 0.30e-3, 445.0), "ThirdLand")
THIRD = GrooveRole(3, (3.3e-3, 3.0e-3, 3.0e-3, 2.4e-3, 0.25e-3, 430.0), "crankcase", drain=True)


def _interface(r: GrooveRole):
    k, (w, depth, height, width, c_land, T) = r.k, r.defaults
    params = (
        BORE,
        parameter(f"groove_width{k}", w, "m", f"Axial width of groove {k}", **_MM),
        parameter(f"groove_depth{k}", depth, "m", f"Radial depth of groove {k} below land {k}", **_MM),
        parameter(f"height{k}", height, "m", f"Axial height of ring {k}", **_MM),
        parameter(f"width{k}", width, "m", f"Radial width of ring {k}", **_MM),
        parameter(f"c_land{k}", c_land, "m", f"Radial clearance of land {k} to the liner (the "
                  "ring's face at the liner, its back this far into the groove less)", **_MM),
        parameter(f"T_groove{k}", T, "K", "Oil temperature in the groove (the piston between "
                  "the lands around it)", display_unit="degC", min=250.0, max=700.0),
        *OIL,
        parameter("omega", 2000.0 * math.pi / 30.0, "rad/s", "Engine speed (the cycle a settle "
                  "takes)", display_unit="rpm", min=1.0, max=2000.0),
        parameter("settle_tol", 1e-4, None, "A settle ends when one cycle changes the groove's "
                  "oil by at most this share of the cycle's supply (or of the oil held)",
                  min=1e-12, max=0.5),
        # as the master's LOC_FLOOR: a change below it is all but nil beside any LOC
        parameter("settle_floor", 1e-6 / 3.6e6, "kg/s", "A settle's change allowed beyond "
                  "settle_tol, as a rate over the cycle (a groove fed a few ug/h settles to "
                  "within it)", display_unit="g/h", min=0.0, max=1e-6),
    )
    gas = dict(min=-10.0, max=10.0)
    below = "the crankcase" if r.below == "crankcase" else f"land {k + 1}"
    ins = (
        input_("a_p", 0.0, "m/s2", "Piston acceleration, + toward the crankcase", min=-1e6, max=1e6),
        input_(f"lift{k}", 0.0, "m", f"Axial lift of ring {k} from its lower flank",
               display_unit="mm", min=0.0, max=2e-3),
        input_(f"mdot_upper{k}", 0.0, "kg/s", f"Gas from land {k} over the ring's upper flank "
               f"into groove {k}", **gas),
        input_(f"mdot_lower{k}", 0.0, "kg/s", f"Gas from groove {k} under the ring's lower "
               f"flank onto {below}", **gas),
        *((input_("mdot_drain", 0.0, "kg/s", "Gas from groove 3 through the drain holes in "
                  "its root to the crankcase", **gas),) if r.drain else ()),
        input_(f"p_behind{k}", 1e5, "Pa", f"Gas pressure in groove {k}", display_unit="bar",
               min=1.0, max=1e9),
        input_("T_gas", 450.0, "K", "Gas temperature in the groove", min=200.0, max=3000.0),
        input_(f"mdot_from_land{k}", 0.0, "kg/s", f"Oil land {k} releases into the groove over "
               f"the ring's upper flank{' (the crown land blows it down)' if k == 1 else ''}",
               **_OIL_IN),
        *((input_(f"mdot_from_land{k + 1}", 0.0, "kg/s", f"Oil the gas carries in from land "
                  f"{k + 1} over the ring's lower flank", **_OIL_IN),) if r.from_below else ()),
        input_("settle", False, None, "On its rising edge the groove takes the periodic state of "
               "the last cycle's inputs (4 pi / omega)"),
    )
    down = r.to_below
    outs = (
        output(f"m_oil_groove{k}", "kg", f"Oil in groove {k}", display_unit="g"),
        output(f"m_upper{k}", "kg", "Of it, the layer on the upper flank", display_unit="g"),
        output(f"fill{k}", None, "Oil over the groove's free volume (its section less the ring's)"),
        output(f"mdot_to_land{k}", "kg/s", f"Oil out over the ring's upper flank onto land {k} "
               "(pumped and blown, step mean)", **_FLOW),
        output(f"mdot_to_{down}", "kg/s", f"Oil out onto {below} (under the ring, pumped and "
               f"blown{', and through the drain holes' if r.drain else ''}; step mean)", **_FLOW),
        output(f"mdot_pumped{k}", "kg/s", "Of both, what the ring squeezed out (ring pumping)",
               **_FLOW),
        output("m_supplied", "kg", "Oil into the groove since t = 0", display_unit="g"),
        output(f"m_to_land{k}", "kg", f"Oil out onto land {k} since t = 0", display_unit="g"),
        output(f"m_to_{down}", "kg", f"Oil out onto {below} since t = 0", display_unit="g"),
        output("m_settled", "kg", "Oil the settles put into the groove (in m_balance)",
               display_unit="g"),
        output("m_balance", "kg", "Groove + out - supplied - settled (zero)", display_unit="g"),
        output("settle_cycles", None, "Exact cycles the last settle ran"),
    )
    return params + ins + outs


class GrooveOil(RingSlave):
    """Oil in a ring groove: in from the lands, out onto them (or the crankcase) by ring
    pumping and the gas (its :class:`GrooveRole` ``role`` names which groove)."""

    role: GrooveRole = SECOND
    default_experiment_times = (0.0, 0.06, 1.0 / 12000.0)
    shared_state = ("groove", "oil", "_drive_inputs", "_oil_at_groove")

    def _v(self, name: str) -> float:
        """A variable of this groove by its name without the number (``lift`` is lift2)."""
        return float(getattr(self, f"{name}{self.role.k}"))

    def _inputs(self) -> tuple:
        """The inputs a step's drive is made of, in :meth:`_drive`'s order."""
        k, r = self.role.k, self.role
        return ("a_p", f"lift{k}", f"mdot_upper{k}", f"mdot_lower{k}", f"p_behind{k}", "T_gas",
                f"mdot_from_land{k}", *((f"mdot_from_land{k + 1}",) if r.from_below else ()),
                *(("mdot_drain",) if r.drain else ()))

    def check_parameters(self):
        problems, k = oil_problems(self), self.role.k
        if not self._v("height") < self._v("groove_width"):
            problems.append(f"height{k} = {self._v('height'):g} m must be below groove_width{k} = "
                            f"{self._v('groove_width'):g} m (the ring needs an axial clearance)")
        covered = self._v("width") - self._v("c_land")
        if not 0.0 < covered < self._v("groove_depth"):
            problems.append(f"width{k} - c_land{k} = {covered:g} m (the ring inside the groove) must "
                            f"lie in (0, groove_depth{k} = {self._v('groove_depth'):g} m)")
        return problems

    def setup(self):
        width = self._v("groove_width")
        self.groove = go.Groove(width, self._v("groove_depth"), self._v("width") - self._v("c_land"),
                                width - self._v("height"), math.pi * self.bore)
        self.oil = make_oil(self)
        self._drive_inputs = self._inputs()
        T = self._v("T_groove")  # a parameter: the oil's viscosities once, not per step
        mu_oil = float(oil_props.viscosity(self.oil, T))
        self._oil_at_groove = (mu_oil, mu_oil / float(oil_props.density(self.oil, T)))
        self.state = go.initial_state()
        self._rates = np.zeros(3)  # onto the land above, below, pumped [kg/s] over the last step
        self._record, self._recorded, self._settle_before, self._settle_cycles = [], 0.0, False, 0
        self._started = False

    def _drive(self, values) -> go.GrooveDrive:
        a_p, lift, upper, lower, p, T_gas, from_above, *rest = values
        from_below = rest.pop(0) if self.role.from_below else 0.0
        drain = rest.pop(0) if self.role.drain else 0.0
        circ, rho0 = self.groove.circumference, self.oil.rho0
        q_gas = circ * p / (R_AIR * T_gas)  # [kg/s] per m^2/s of volume flow per circumference
        mu_oil, nu_oil = self._oil_at_groove
        return go.GrooveDrive(a_p, lift, (from_above / (rho0 * circ), from_below / (rho0 * circ)),
                              (-upper / q_gas, lower / q_gas), float(gas_viscosity(T_gas)) / mu_oil,
                              nu_oil, drain / q_gas)

    def step(self, t, h):
        k, clearance = self.role.k, self.groove.clearance
        lift = self._v("lift")
        if not lift <= clearance * (1.0 + 1e-9):
            raise FmiError(f"lift{k} = {lift:g} m exceeds the axial clearance groove_width{k} - "
                           f"height{k} = {clearance:g} m; valid range [0, {clearance:g}] m")
        if not self._started:  # the ring starts where the first input puts it
            self.state = go.initial_state(min(lift, clearance))
            self._started = True
        if self.settle and not self._settle_before:
            self._settle(t)
        self._settle_before = bool(self.settle)
        values = tuple(float(getattr(self, n)) for n in self._drive_inputs)
        new = go.step(self.groove, self.state, self._drive(values), h)
        d = (new.moved - self.state.moved) * self.groove.circumference * self.oil.rho0 / h
        self._rates = np.array([d[go.PUMPED_UP] + d[go.BLOWN_UP],
                                d[go.PUMPED_DOWN] + d[go.BLOWN_DOWN] + d[go.DRAINED],
                                d[go.PUMPED_UP] + d[go.PUMPED_DOWN]])
        self.state = new
        period = 4.0 * math.pi / self.omega
        self._recorded = last_cycle.keep(self._record, self._recorded, h, values, period)

    def _settle(self, t):
        """The groove's periodic state under the inputs of the last cycle (4 pi / omega)."""
        k = self.role.k
        values, dts = last_cycle.recorded(self._record, self._recorded, 4.0 * math.pi / self.omega,
                                          f"groove {k}", t)
        floor = self.settle_floor / (self.oil.rho0 * self.groove.circumference)
        report = go.settle(self.groove, self.state, [self._drive(v) for v in values], dts,
                           self.settle_tol, floor)
        if not report.converged:
            raise FmiError(f"settle of groove {k} at t = {t:g} s: its oil did not repeat within "
                           f"settle_tol = {self.settle_tol:g} after {report.cycles} cycles (change "
                           f"{report.change:.3g} of the supply); valid: inputs that repeat each "
                           f"cycle, or a larger settle_tol")
        st = self.state
        added = float(report.oil.sum() - st.oil.sum())
        self.state = go.GrooveState(report.oil.copy(), st.lift, st.moved.copy(), st.settled + added)
        self._settle_cycles = report.cycles

    def compute_outputs(self):
        st, g, k, down = self.state, self.groove, self.role.k, self.role.to_below
        per_m2 = g.circumference * self.oil.rho0  # kg per m^2 of volume per circumference
        m = st.moved * per_m2
        setattr(self, f"m_oil_groove{k}", float(st.oil.sum()) * per_m2)
        setattr(self, f"m_upper{k}", float(st.oil[go.UP_GAP] + st.oil[go.UP_BACK]) * per_m2)
        setattr(self, f"fill{k}", float(st.oil.sum()) / g.free)
        up_rate, down_rate, pumped = (float(r) for r in self._rates)
        setattr(self, f"mdot_to_land{k}", up_rate)
        setattr(self, f"mdot_to_{down}", down_rate)
        setattr(self, f"mdot_pumped{k}", pumped)
        self.m_supplied = float(m[go.SUPPLIED])
        setattr(self, f"m_to_land{k}", float(m[go.PUMPED_UP] + m[go.BLOWN_UP]))
        setattr(self, f"m_to_{down}", float(m[go.PUMPED_DOWN] + m[go.BLOWN_DOWN] + m[go.DRAINED]))
        self.m_settled = st.settled * per_m2
        self.m_balance = go.balance(st) * per_m2
        self.settle_cycles = float(self._settle_cycles)


class FirstGroove(GrooveOil):
    """Oil in groove 1: what the crown land blows down in, out onto the crown land's foot
    and the second land's top by ring pumping and the gas."""

    description = ("Oil in the top ring's groove: inertia (seed 000 Eq. 11), ring pumping and "
                   "gas drag (Eq. 15) move what the crown land blows down into it back up or "
                   "down onto the second land")
    role = FIRST
    interface = _interface(FIRST)


class SecondGroove(GrooveOil):
    """Oil in groove 2: in from both lands, out onto both by ring pumping and the gas."""

    description = ("Oil in the second ring's groove: inertia (seed 000 Eq. 11), ring pumping "
                   "(the flank clearances' squeeze) and gas drag (Eq. 15) move it between the "
                   "second and third lands")
    role = SECOND
    interface = _interface(SECOND)


class ThirdGroove(GrooveOil):
    """Oil in groove 3: in from the third land, back onto it by ring pumping and the gas,
    out to the crankcase under the ring and through the drain holes."""

    description = ("Oil in the oil control ring's groove: inertia (seed 000 Eq. 11), ring "
                   "pumping and gas drag (Eq. 15) back onto the third land, the rest to the "
                   "crankcase under the ring and through the drain holes")
    role = THIRD
    interface = _interface(THIRD)
