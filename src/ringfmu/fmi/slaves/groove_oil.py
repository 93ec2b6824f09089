"""SecondGroove unit: the oil held in groove 2, behind and beside the second ring.

Physics: :mod:`ringfmu.physics.groove_oil` (the layers in the flank clearances and the
back; inertia along the root wall, seed 000 Eq. 11; ring pumping, the squeeze of the
flank clearances; the gas through them dragging the oil, seed 000 Eq. 15), its periodic
state by Anderson-mixed exact cycles.

It sits on the path past the second ring (issue 24; seed 000 §5: at throttled load oil
reaches the top ring "passing the second ring groove"): the second land releases oil into
it over the ring's upper flank (OilTransport ``mdot_release_groove2``), the gas leaving
the third land over the ring's lower flank carries oil into it (ThirdLand
``mdot_up_groove2``); it gives oil back onto the second land's foot (OilTransport
``mdot_from_groove2``) and onto the third land's top (ThirdLand ``mdot_from_groove2``).

Defaults: groove 2 and the second ring of the GasNetwork unit (2.3 mm wide, 4.0 mm deep;
ring 2.0 mm high, 3.4 mm wide; 0.30 mm land clearance), SAE 10W40 at 445 K (between the
second land's 460 K and the third's 430 K).
"""
from __future__ import annotations

import math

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


def _interface():
    params = (
        BORE,
        parameter("groove_width2", 2.3e-3, "m", "Axial width of groove 2", **_MM),
        parameter("groove_depth2", 4.0e-3, "m", "Radial depth of groove 2 below the second land",
                  **_MM),
        parameter("height2", 2.0e-3, "m", "Axial height of the second ring", **_MM),
        parameter("width2", 3.4e-3, "m", "Radial width of the second ring", **_MM),
        parameter("c_land2", 0.30e-3, "m", "Radial clearance of the second land to the liner "
                  "(the ring's face at the liner, its back this far into the groove less)", **_MM),
        parameter("T_groove2", 445.0, "K", "Oil temperature in the groove (the piston between "
                  "the second and third lands)", display_unit="degC", min=250.0, max=700.0),
        *OIL,
        parameter("omega", 2000.0 * math.pi / 30.0, "rad/s", "Engine speed (the cycle a settle "
                  "takes)", display_unit="rpm", min=1.0, max=2000.0),
        parameter("settle_tol", 1e-4, None, "A settle ends when one cycle changes the groove's "
                  "oil by at most this share of the cycle's supply (or of the oil held)",
                  min=1e-12, max=0.5),
    )
    gas = dict(min=-10.0, max=10.0)
    ins = (
        input_("a_p", 0.0, "m/s2", "Piston acceleration, + toward the crankcase", min=-1e6, max=1e6),
        input_("lift2", 0.0, "m", "Axial lift of the second ring from its lower flank",
               display_unit="mm", min=0.0, max=2e-3),
        input_("mdot_upper2", 0.0, "kg/s", "Gas from the second land over the ring's upper flank "
               "into groove 2", **gas),
        input_("mdot_lower2", 0.0, "kg/s", "Gas from groove 2 under the ring's lower flank onto "
               "the third land", **gas),
        input_("p_behind2", 1e5, "Pa", "Gas pressure in groove 2", display_unit="bar", min=1.0,
               max=1e9),
        input_("T_gas", 450.0, "K", "Gas temperature in the groove", min=200.0, max=3000.0),
        input_("mdot_from_land2", 0.0, "kg/s", "Oil the second land releases into the groove "
               "over the ring's upper flank (OilTransport mdot_release_groove2)", **_OIL_IN),
        input_("mdot_from_land3", 0.0, "kg/s", "Oil the gas carries in from the third land over "
               "the ring's lower flank (ThirdLand mdot_up_groove2)", **_OIL_IN),
        input_("settle", False, None, "On its rising edge the groove takes the periodic state of "
               "the last cycle's inputs (4 pi / omega)"),
    )
    outs = (
        output("m_oil_groove2", "kg", "Oil in groove 2", display_unit="g"),
        output("m_upper2", "kg", "Of it, the layer on the upper flank", display_unit="g"),
        output("fill2", None, "Oil over the groove's free volume (its section less the ring's)"),
        output("mdot_to_land2", "kg/s", "Oil out over the ring's upper flank onto the second "
               "land (pumped and blown, step mean)", **_FLOW),
        output("mdot_to_land3", "kg/s", "Oil out over the ring's lower flank onto the third "
               "land (pumped and blown, step mean)", **_FLOW),
        output("mdot_pumped2", "kg/s", "Of both, what the ring squeezed out (ring pumping)",
               **_FLOW),
        output("m_supplied", "kg", "Oil into the groove since t = 0", display_unit="g"),
        output("m_to_land2", "kg", "Oil out onto the second land since t = 0", display_unit="g"),
        output("m_to_land3", "kg", "Oil out onto the third land since t = 0", display_unit="g"),
        output("m_settled", "kg", "Oil the settles put into the groove (in m_balance)",
               display_unit="g"),
        output("m_balance", "kg", "Groove + out - supplied - settled (zero)", display_unit="g"),
        output("settle_cycles", None, "Exact cycles the last settle ran"),
    )
    return params + ins + outs


class SecondGroove(RingSlave):
    """Oil in groove 2: in from both lands, out onto both by ring pumping and the gas."""

    description = ("Oil in the second ring's groove: inertia (seed 000 Eq. 11), ring pumping "
                   "(the flank clearances' squeeze) and gas drag (Eq. 15) move it between the "
                   "second and third lands")
    default_experiment_times = (0.0, 0.06, 1.0 / 12000.0)
    interface = _interface()
    shared_state = ("groove", "oil")

    DRIVE_INPUTS = ("a_p", "lift2", "mdot_upper2", "mdot_lower2", "p_behind2", "T_gas",
                    "mdot_from_land2", "mdot_from_land3")

    def check_parameters(self):
        problems = oil_problems(self)
        if not self.height2 < self.groove_width2:
            problems.append(f"height2 = {self.height2:g} m must be below groove_width2 = "
                            f"{self.groove_width2:g} m (the ring needs an axial clearance)")
        covered = self.width2 - self.c_land2
        if not 0.0 < covered < self.groove_depth2:
            problems.append(f"width2 - c_land2 = {covered:g} m (the ring inside the groove) must "
                            f"lie in (0, groove_depth2 = {self.groove_depth2:g} m)")
        return problems

    def setup(self):
        self.groove = go.Groove(self.groove_width2, self.groove_depth2, self.width2 - self.c_land2,
                                self.groove_width2 - self.height2, math.pi * self.bore)
        self.oil = make_oil(self)
        self.state = go.initial_state()
        self._rates = np.zeros(3)  # onto land 2, onto land 3, pumped [kg/s] over the last step
        self._record, self._recorded, self._settle_before, self._settle_cycles = [], 0.0, False, 0
        self._started = False

    def _drive(self, values) -> go.GrooveDrive:
        v = dict(zip(self.DRIVE_INPUTS, values))
        circ, rho0 = self.groove.circumference, self.oil.rho0
        q_gas = circ * v["p_behind2"] / (R_AIR * v["T_gas"])  # [kg/s] per m^2/s of volume flow
        mu_oil = float(oil_props.viscosity(self.oil, self.T_groove2))
        rho_oil = float(oil_props.density(self.oil, self.T_groove2))
        return go.GrooveDrive(
            v["a_p"], v["lift2"], (v["mdot_from_land2"] / (rho0 * circ), v["mdot_from_land3"] / (rho0 * circ)),
            (-v["mdot_upper2"] / q_gas, v["mdot_lower2"] / q_gas),
            float(gas_viscosity(v["T_gas"])) / mu_oil, mu_oil / rho_oil)

    def step(self, t, h):
        clearance = self.groove.clearance
        if not self.lift2 <= clearance * (1.0 + 1e-9):
            raise FmiError(f"lift2 = {self.lift2:g} m exceeds the axial clearance groove_width2 - "
                           f"height2 = {clearance:g} m; valid range [0, {clearance:g}] m")
        if not self._started:  # the ring starts where the first input puts it
            self.state = go.initial_state(min(self.lift2, clearance))
            self._started = True
        if self.settle and not self._settle_before:
            self._settle(t)
        self._settle_before = bool(self.settle)
        values = tuple(float(getattr(self, k)) for k in self.DRIVE_INPUTS)
        new = go.step(self.groove, self.state, self._drive(values), h)
        d = (new.moved - self.state.moved) * self.groove.circumference * self.oil.rho0 / h
        self._rates = np.array([d[go.PUMPED_UP] + d[go.BLOWN_UP], d[go.PUMPED_DOWN] + d[go.BLOWN_DOWN],
                                d[go.PUMPED_UP] + d[go.PUMPED_DOWN]])
        self.state = new
        period = 4.0 * math.pi / self.omega
        self._recorded = last_cycle.keep(self._record, self._recorded, h, values, period)

    def _settle(self, t):
        """The groove's periodic state under the inputs of the last cycle (4 pi / omega)."""
        values, dts = last_cycle.recorded(self._record, self._recorded, 4.0 * math.pi / self.omega,
                                          "groove 2", t)
        report = go.settle(self.groove, self.state, [self._drive(v) for v in values], dts,
                           self.settle_tol)
        if not report.converged:
            raise FmiError(f"settle of groove 2 at t = {t:g} s: its oil did not repeat within "
                           f"settle_tol = {self.settle_tol:g} after {report.cycles} cycles (change "
                           f"{report.change:.3g} of the supply); valid: inputs that repeat each "
                           f"cycle, or a larger settle_tol")
        st = self.state
        added = float(report.oil.sum() - st.oil.sum())
        self.state = go.GrooveState(report.oil.copy(), st.lift, st.moved.copy(), st.settled + added)
        self._settle_cycles = report.cycles

    def compute_outputs(self):
        st, g = self.state, self.groove
        per_m2 = g.circumference * self.oil.rho0  # kg per m^2 of volume per circumference
        m = st.moved * per_m2
        self.m_oil_groove2 = float(st.oil.sum()) * per_m2
        self.m_upper2 = float(st.oil[go.UP_GAP] + st.oil[go.UP_BACK]) * per_m2
        self.fill2 = float(st.oil.sum()) / g.free
        self.mdot_to_land2, self.mdot_to_land3, self.mdot_pumped2 = (float(r) for r in self._rates)
        self.m_supplied = float(m[go.SUPPLIED])
        self.m_to_land2 = float(m[go.PUMPED_UP] + m[go.BLOWN_UP])
        self.m_to_land3 = float(m[go.PUMPED_DOWN] + m[go.BLOWN_DOWN])
        self.m_settled = st.settled * per_m2
        self.m_balance = go.balance(st) * per_m2
        self.settle_cycles = float(self._settle_cycles)
