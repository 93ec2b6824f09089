"""CrownLand unit: oil on the crown land (top land) and what leaves it for the chamber.

Physics: :mod:`ringfmu.physics.crown_land` (the crevice film moved by gas shear and
inertia, seed 000 Eq. 11 and 15; throw-off of the bead the fire edge holds by
capillarity, seed 001 Eq. 6-7; evaporation, seed 000 Eq. 19-24 with a laminar
crevice's transfer coefficient), :mod:`ringfmu.physics.crown_settle` (its periodic state).

Its sources are the oil the top ring scrapes up (RingLinerLubrication), the oil the
reverse gas carries up the top ring gap (OilTransport) and, where the system has groove 1's
oil, what that groove gives up over the ring's upper flank (FirstGroove); what it throws off and
evaporates is the LOC that took the crown land's path, what the gas blows down over the
top ring goes into groove 1.

Defaults: the top land of the GasNetwork unit (12 mm high, 0.35 mm clearance, 520 K),
SAE 10W40, the pseudo-species of LinerVaporization.
"""
from __future__ import annotations

import math

import numpy as np
from pythonfmu.enums import Fmi2Status

from ...physics import crown_land as cl
from ...physics import crown_settle
from ...physics import liner_vapor as lv
from ..interface import FmiError, input_, output, parameter
from ..slave import RingSlave
from . import last_cycle
from .crank_kinematics import BORE
from .oil_params import OIL, make_oil, oil_problems
from .species_params import SPECIES, species_data, species_problems

_FLOW = dict(display_unit="g/h", min=-10.0, max=10.0)
_OIL_IN = dict(display_unit="g/h", min=0.0, max=10.0)


def _interface():
    params = (
        BORE,
        parameter("h_land1", 12.0e-3, "m", "Axial height of the crown land (top ring groove's "
                  "upper flank to the fire edge)", display_unit="mm", min=1e-3, max=0.1),
        parameter("c_land1", 0.35e-3, "m", "Radial piston-to-liner clearance of the crown land",
                  display_unit="mm", min=2e-5, max=5e-3),
        parameter("T_land1", 520.0, "K", "Piston temperature of the crown land", display_unit="degC",
                  min=300.0, max=800.0),
        *OIL, *SPECIES,
        parameter("n_cells", 40, None, "Cells along the land", min=4, max=2000),
        parameter("omega", 2000.0 * math.pi / 30.0, "rad/s", "Engine speed (the cycle a settle "
                  "and the cycle means are taken over)", display_unit="rpm", min=1.0, max=2000.0),
        parameter("settle_tol", 1e-4, None, "A settle ends when one cycle changes the land's "
                  "oil by at most this share of its supply and the film by this share of the "
                  "oil through the land", min=1e-12, max=0.5),
    )
    ins = (
        input_("a_p", 0.0, "m/s2", "Piston acceleration, + toward the crankcase", min=-1e6, max=1e6),
        input_("mdot_topland", 0.0, "kg/s", "Gas from the cylinder into the crown land",
               min=-10.0, max=10.0),
        input_("mdot_gap1", 0.0, "kg/s", "Gas through the top ring gap, + toward the crankcase",
               min=-10.0, max=10.0),
        input_("mdot_upper1", 0.0, "kg/s", "Gas over the top ring's upper flank into groove 1",
               min=-10.0, max=10.0),
        input_("p_crown", 1e5, "Pa", "Gas pressure on the crown land", display_unit="bar",
               min=1.0, max=1e9),
        input_("T_gas_crown", 520.0, "K", "Gas temperature on the crown land", min=200.0, max=3000.0),
        input_("mdot_up_scrape", 0.0, "kg/s", "Oil the top ring leaves above itself at its TDC (its up-scraping)", **_OIL_IN),
        input_("mdot_from_groove1", 0.0, "kg/s", "Oil groove 1 gives up over the top ring's upper "
               "flank onto the land's foot (FirstGroove: ring pumping, gas drag)", **_OIL_IN),
        input_("mdot_reverse_oil", 0.0, "kg/s", "Oil the reverse gas carries up the top ring gap",
               **_OIL_IN),
        input_("settle", False, None, "On its rising edge the land takes the periodic state of "
               "the last cycle's inputs (4 pi / omega)"),
    )
    outs = (
        output("m_oil_crown", "kg", "Oil on the crown land (film and the fire edge's bead)",
               display_unit="g"),
        output("m_bead", "kg", "Oil in the bead at the fire edge", display_unit="g"),
        output("h_mean", "m", "Mean film on the land", display_unit="um"),
        output("h_edge", "m", "Film next to the fire edge", display_unit="um"),
        output("h_max", "m", "Thickest film on the land (beyond c_land1 the crevice is bridged "
               "to the liner, which the model does not resolve: a warning is logged)",
               display_unit="um"),
        output("mdot_throw_off", "kg/s", "LOC: oil thrown off the fire edge (step mean)", **_FLOW),
        output("mdot_vap_crown", "kg/s", "LOC: oil evaporated from the land (step mean)", **_FLOW),
        output("mdot_loc_crown", "kg/s", "LOC through the crown land: thrown off + evaporated",
               **_FLOW),
        output("mdot_returned", "kg/s", "Oil blown down over the top ring into groove 1", **_FLOW),
        output("mdot_loc_crown_cycle", "kg/s", "LOC through the crown land, mean of the last "
               "complete cycle", **_FLOW),
        output("m_supplied", "kg", "Oil onto the land since t = 0", display_unit="g"),
        output("m_thrown", "kg", "Oil thrown off since t = 0", display_unit="g"),
        output("m_vap", "kg", "Oil evaporated from the land since t = 0", display_unit="g"),
        output("m_returned", "kg", "Oil blown into groove 1 since t = 0", display_unit="g"),
        output("m_settled", "kg", "Oil the settles put onto the land (in m_balance)", display_unit="g"),
        output("m_balance", "kg", "Land + thrown + evaporated + returned - supplied - settled (zero)",
               display_unit="g"),
        output("settle_cycles", None, "Exact cycles the last settle ran"),
    )
    return params + ins + outs


class CrownLand(RingSlave):
    """The crown land's oil film: supply from below, throw-off, evaporation, blow-down."""

    description = ("Oil on the crown land (seed 000 Eq. 11, 15, 19-24): gas shear and inertia "
                   "move it, the fire edge throws off what capillarity cannot hold (seed 001 "
                   "Eq. 6-7), the hot land evaporates it")
    default_experiment_times = (0.0, 0.06, 1.0 / 12000.0)
    interface = _interface()
    shared_state = ("land",)

    #: the inputs a step's drive is made of, recorded over the last cycle for a settle
    DRIVE_INPUTS = ("a_p", "mdot_topland", "mdot_gap1", "mdot_upper1", "p_crown", "T_gas_crown",
                    "mdot_up_scrape", "mdot_reverse_oil", "mdot_from_groove1")

    def check_parameters(self):
        return oil_problems(self) + species_problems(self)

    def setup(self):
        species, x = species_data(self)
        try:
            self.land = cl.CrownLand(self.h_land1, self.c_land1, math.pi * self.bore,
                                     int(self.n_cells), make_oil(self), tuple(species),
                                     lv.mass_fractions(species, x), self.T_land1)
            self.land.sigma  # the species must have a surface tension at the land's temperature
        except ValueError as err:
            raise FmiError(str(err)) from err
        self.state = cl.initial_state(self.land)
        self._rates = np.zeros(3)  # thrown, evaporated, returned [kg/s] over the last step
        self._record, self._recorded, self._settle_before, self._settle_cycles = [], 0.0, False, 0
        self._settled, self._bridged = 0.0, False
        self._cycle = (0.0, 0.0, 0.0)  # start time, LOC at its start, last cycle's mean

    def _drive(self, values) -> cl.CrownDrive:
        v = dict(zip(self.DRIVE_INPUTS, values))
        return cl.CrownDrive(v["a_p"], v["mdot_topland"], v["mdot_gap1"] + v["mdot_upper1"],
                             v["p_crown"], v["T_gas_crown"],
                             v["mdot_up_scrape"] + v["mdot_reverse_oil"] + v["mdot_from_groove1"])

    def step(self, t, h):
        if self.settle and not self._settle_before:
            self._settle(t)
        self._settle_before = bool(self.settle)
        values = tuple(float(getattr(self, k)) for k in self.DRIVE_INPUTS)
        try:
            new = cl.step(self.land, self.state, self._drive(values), h)
        except RuntimeError as err:
            raise FmiError(f"crown land at t = {t + h:g} s: {err}") from err
        circ = self.land.circumference
        self._rates = np.array([(new.thrown - self.state.thrown).sum(),
                                (new.evaporated - self.state.evaporated).sum(),
                                (new.returned - self.state.returned).sum()]) * circ / h
        self.state = new
        thickest = float(new.m.sum(axis=1).max()) / self.land.rho
        if thickest > self.c_land1 and not self._bridged:
            self._bridged = True
            self.log(f"crown land at t = {t + h:g} s: a film of {thickest:g} m fills the "
                     f"clearance c_land1 = {self.c_land1:g} m (a bridge to the liner, not "
                     f"resolved; the film is moved as if the gas channel were still open)",
                     Fmi2Status.warning)
        period = 4.0 * math.pi / self.omega
        self._recorded = last_cycle.keep(self._record, self._recorded, h, values, period)
        start, m0, _ = self._cycle
        loc = self._loc()
        if t + h - start >= period * (1.0 - 1e-9):
            self._cycle = (t + h, loc, (loc - m0) / (t + h - start))

    def _loc(self) -> float:
        return float((self.state.thrown + self.state.evaporated).sum()) * self.land.circumference

    def _settle(self, t):
        """The land's periodic state under the inputs of the last cycle (4 pi / omega)."""
        values, dts = last_cycle.recorded(self._record, self._recorded, 4.0 * math.pi / self.omega,
                                          "the crown land", t)
        drives = [self._drive(v) for v in values]
        report = crown_settle.settle(self.land, self.state, drives, dts, self.settle_tol)
        if not report.converged:
            raise FmiError(f"settle at t = {t:g} s: the crown land's oil did not repeat within "
                           f"settle_tol = {self.settle_tol:g} after {report.cycles} cycles (change "
                           f"{report.change:.3g} of the oil through the land); valid: inputs that "
                           f"repeat each cycle, or a larger settle_tol")
        added = cl.film_mass(self.land, report.state) - cl.film_mass(self.land, self.state)
        self.state = cl.CrownState(report.state.m, report.state.rim, *(
            a.copy() for a in (self.state.supplied, self.state.returned, self.state.thrown,
                               self.state.evaporated)))
        self._settled += added
        self._settle_cycles = report.cycles

    def compute_outputs(self):
        land, st = self.land, self.state
        circ = land.circumference
        self.m_oil_crown = cl.film_mass(land, st)
        self.m_bead = float(st.rim.sum()) * circ
        h = st.m.sum(axis=1) / land.rho
        self.h_mean, self.h_edge, self.h_max = float(h.mean()), float(h[-1]), float(h.max())
        self.mdot_throw_off, self.mdot_vap_crown, self.mdot_returned = (float(r) for r in self._rates)
        self.mdot_loc_crown = self.mdot_throw_off + self.mdot_vap_crown
        self.mdot_loc_crown_cycle = float(self._cycle[2])
        self.m_supplied, self.m_thrown, self.m_vap, self.m_returned = (
            float(a.sum()) * circ for a in (st.supplied, st.thrown, st.evaporated, st.returned))
        self.m_settled = self._settled
        self.m_balance = cl.balance(land, st) - self._settled
        self.settle_cycles = float(self._settle_cycles)
