"""OilTransport and ThirdLand units: oil on the second and on the third land, moved by
gas shear and inertia.

Physics: :mod:`ringfmu.physics.land_oil` (film mass balance of seed 000 Eq. 16-17 with
the Couette-Poiseuille and inertia fluxes of Eq. 10-15), :mod:`ringfmu.physics.hybrid_flow`
(pressure-driven gas flow of Eq. 6 away from the gaps, the trained flow-field predictor
of Fig. 10 around the top ring gap), weights from the FMU's resources
(``flowfield.npz``, exported by ``ringfmu train-flowfield``; numpy inference, no torch).

Both lands take the same physics (issue 24: "the same transport physics as the second
land"); a :class:`LandRole` names what differs, the rings above and below, the vessel
above the upper ring and where oil comes in through a gap:

* OilTransport, the second land: the top ring down-scrapes onto it, reverse gas carries
  its oil up the top ring gap (LOC, to the crown land), and oil the third land's gas
  carries up comes in at the second ring gap (``mdot_from_gap2``) and over the second
  ring's upper flank from groove 2 (``mdot_from_groove2``).
* ThirdLand, between the second ring and the oil control ring: the second ring
  down-scrapes onto it (the streak's part behind the oil ring gap), the second land's
  oil comes through the second ring gap (``mdot_from_gap2``), and gas flowing up through
  that gap (the throttled engine's intake, the lands' pressures reversed) carries its oil
  up onto the second land (seed 000 §5: the path past the second ring at throttled
  load), and so does gas leaving over the second ring's lower flank into groove 2
  (``mdot_up_groove2``: onto the second land at once, or into the SecondGroove unit where
  the system has it, whose oil comes back over that flank as ``mdot_from_groove2``).  The predictor was trained on the top ring gap's jet onto the second land
  (seed 000 Fig. 10); the third land takes the pressure-driven flow everywhere.

Defaults: the lands of the GasNetwork unit (second: 6 mm high, 0.30 mm clearance, 0.3 mm
chamfers, 460 K; third: 5 mm, 0.25 mm, 0.3 mm, 430 K), the hot end gaps 0.45 / 0.7 /
0.5 mm, the gap positions of RingDynamics (0, 120, 240 deg), SAE 10W40.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property
from pathlib import Path

import numpy as np

from ... import MODELS
from ...physics import hybrid_flow, land_kernel, land_oil
from ...physics.land_gas import CrossSection
from ..interface import FmiError, input_, output, parameter
from ..slave import RingSlave
from . import last_cycle
from .crank_kinematics import BORE
from .oil_params import OIL, make_oil, oil_problems

N_SECTORS = 24
WEIGHTS = "flowfield.npz"  # the exported predictor (numpy inference, no torch)
_FLOW = dict(display_unit="g/h", min=-10.0, max=10.0)


@dataclass(frozen=True)
class LandRole:
    """What tells one land's unit from another's: the land k (between rings k - 1 and k),
    the vessel above ring k - 1, the outputs of the oil carried up through the upper gap,
    the inputs that bring oil in from the neighbouring land and where, whether the
    trained predictor may be used, the defaults of the land (height, clearance, chamfers,
    temperature), the upper and lower hot end gaps and the lower ring's axial clearance
    [SI], and whether the upper ring's lower flank passes oil with the gas."""

    k: int
    above: str
    up_rate: str
    up_mass: str
    up_text: str
    #: (input, where it enters: 0 the upper gap, 1 the lower gap, 2 over the lower
    #: ring's upper flank, 3 over the upper ring's lower flank, description)
    inflows: tuple
    predictor: bool
    land: tuple
    gaps: tuple
    clearance: float
    #: the gas leaving over the upper ring's lower flank takes the oil into its groove
    upper_flank: bool = False

    @cached_property
    def names(self) -> dict:
        """The second land unit's variable names that this land's unit names otherwise."""
        if self.k == 2:
            return {}
        k, up, r = self.k, self.k - 1, self
        return {"h_land2": f"h_land{k}", "c_land2": f"c_land{k}", "gap_width1": f"gap_width{up}",
                "gap_width2": f"gap_width{k}", "clearance2": f"clearance{k}", "lift2": f"lift{k}",
                "p_crown": f"p_{r.above}", "p_land2": f"p_land{k}", "T_gas_land2": f"T_gas_land{k}",
                "mdot_gap1": f"mdot_gap{up}", "mdot_gap2": f"mdot_gap{k}",
                "mdot_lower1": f"mdot_lower{up}", "mdot_upper2": f"mdot_upper{k}",
                "phi_gap1": f"phi_gap{up}", "phi_gap2": f"phi_gap{k}",
                "m_oil_land2": f"m_oil_land{k}", "mdot_loc_gap1": r.up_rate, "m_loc": r.up_mass,
                "mdot_release_gap2": f"mdot_release_gap{k}",
                "mdot_release_groove2": f"mdot_release_groove{k}",
                "chamfer_top": f"chamfer_top{r.own}", "chamfer_bottom": f"chamfer_bottom{r.own}",
                "T_oil": f"T_oil{r.own}"}

    @property
    def own(self) -> str:
        """Suffix of the names two lands' units would share for different facts (their
        chamfers and oil temperature): none on the second land's, the land's number else."""
        return "" if self.k == 2 else str(self.k)


SECOND = LandRole(2, "crown", "mdot_loc_gap1", "m_loc", "LOC: oil carried up through the top "
                  "ring gap",
                  (("mdot_from_gap2", 1, "Oil the gas carries up through the second ring gap from "
                    "the third land (ThirdLand)"),
                   ("mdot_from_groove2", 2, "Oil the gas carries up through groove 2 from the "
                    "third land, over the second ring's upper flank (ThirdLand, or SecondGroove's "
                    "mdot_to_land2)"),
                   ("mdot_from_groove1", 3, "Oil out of groove 1 over the top ring's lower flank, "
                    "evenly along the land's top row (FirstGroove's mdot_to_land2)")),
                  True, (6.0e-3, 0.30e-3, 0.3e-3, 460.0), (0.45e-3, 0.7e-3), 0.30e-3)
THIRD = LandRole(3, "land2", "mdot_up_gap2", "m_up", "Oil carried up through the second ring "
                 "gap onto the second land",
                 (("mdot_from_gap2", 0, "Oil coming down through the second ring gap from the "
                   "second land (OilTransport's mdot_release_gap2)"),
                  ("mdot_from_groove2", 3, "Oil out of groove 2 over the second ring's lower "
                   "flank, evenly along the land's top row (SecondGroove's mdot_to_land3)"),
                  ("mdot_from_groove3", 2, "Oil out of groove 3 over the oil ring's upper flank, "
                   "evenly along the land's bottom row (ThirdGroove's mdot_to_land3)")),
                 False, (5.0e-3, 0.25e-3, 0.3e-3, 430.0), (0.7e-3, 0.5e-3), 0.30e-3,
                 upper_flank=True)


def _interface(r: LandRole):
    k, up, lo = r.k, r.k - 1, r.k
    h, c, chamfer, T = r.land
    params = (
        BORE,
        parameter(f"h_land{k}", h, "m", f"Axial height of land {k}", display_unit="mm",
                  min=1e-3, max=0.05),
        parameter(f"c_land{k}", c, "m", f"Radial piston-to-liner clearance of land {k}",
                  display_unit="mm", min=2e-5, max=5e-3),
        parameter(f"chamfer_top{r.own}", chamfer, "m", f"45-degree chamfer at groove {up}'s "
                  "lower edge", display_unit="mm", min=0.0, max=3e-3),
        parameter(f"chamfer_bottom{r.own}", chamfer, "m", f"45-degree chamfer at groove {lo}'s "
                  "upper edge", display_unit="mm", min=0.0, max=3e-3),
        parameter(f"gap_width{up}", r.gaps[0], "m", f"Hot end gap of ring {up} (the land's upper "
                  f"gap: the width of its jet)", display_unit="mm", min=1e-5, max=0.01),
        parameter(f"gap_width{lo}", r.gaps[1], "m", f"Hot end gap of ring {lo} (the width the "
                  "land releases oil and gas through)", display_unit="mm", min=1e-5, max=0.01),
        parameter("streak_width", 0.5e-3, "m", "Width of the streak's supply (the oil control "
                  "ring's hot end gap)", display_unit="mm", min=0.0, max=0.01),
        parameter(f"clearance{lo}", r.clearance, "m", f"Axial clearance of ring {lo} in its groove",
                  display_unit="mm", min=1e-6, max=2e-3),
        *OIL,
        parameter("h_land_initial", 0.0, "m", "Initial oil film on the land", display_unit="um",
                  min=0.0, max=1e-4),
        parameter("nx", 0, None, "Cells around the land; 0: two across the narrowest of the "
                  "gaps and the streak, none under 0.1 mm (land_oil.cells_for)", min=0,
                  max=land_oil.MAX_CELLS),
        parameter("ny", 12, None, "Cells along the land", min=2, max=200),
        *((parameter("use_predictor", True, None, "Use the trained flow field around the top "
                     "ring gap (else the pressure-driven model everywhere)"),) if r.predictor else ()),
        parameter("settle_tol", 1e-3, None, "A settle (input settle) stops when one cycle changes "
                  "the land's oil by at most this share of its supply and the film by this share "
                  "of itself", min=1e-8, max=0.1),
    )
    flow = dict(min=-1.0, max=1.0)
    ins = (
        input_(f"mdot_gap{up}", 0.0, "kg/s", f"Gas through ring {up}'s gap, + toward the crankcase",
               **flow),
        input_(f"mdot_gap{lo}", 0.0, "kg/s", f"Gas through ring {lo}'s gap, + toward the crankcase",
               **flow),
        input_(f"mdot_lower{up}", 0.0, "kg/s", f"Gas from groove {up} under ring {up} onto the land",
               **flow),
        input_(f"mdot_upper{lo}", 0.0, "kg/s", f"Gas from the land over ring {lo} into groove {lo}",
               **flow),
        input_(f"p_{r.above}", 1e5, "Pa", f"Gas pressure above ring {up}", display_unit="bar",
               min=1.0, max=1e9),
        input_(f"p_land{k}", 1e5, "Pa", f"Gas pressure on land {k}", display_unit="bar",
               min=1.0, max=1e9),
        input_(f"T_gas_land{k}", 450.0, "K", f"Gas temperature on land {k}", min=200.0,
               max=2000.0),
        input_("a_p", 0.0, "m/s2", "Piston acceleration, + toward the crankcase", min=-1e6, max=1e6),
        input_("mdot_supply", 0.0, "kg/s", f"Oil onto the land (ring {up} down-scraping)",
               display_unit="g/h", min=0.0, max=1.0),
        input_("mdot_supply_streak", 0.0, "kg/s", "Part of mdot_supply from the streak behind the "
               "oil ring gap: it enters at phi_supply, the rest evenly around the land",
               display_unit="g/h", min=0.0, max=1.0),
        input_("phi_supply", 240.0, "deg", "Circumferential position of the streak's supply (oil ring gap)",
               min=-360.0, max=720.0),
        input_(f"phi_gap{up}", 120.0 * (up - 1), "deg", f"Circumferential position of ring {up}'s gap",
               min=-360.0, max=720.0),
        input_(f"phi_gap{lo}", 120.0 * (lo - 1), "deg", f"Circumferential position of ring {lo}'s gap",
               min=-360.0, max=720.0),
        input_(f"lift{lo}", 0.0, "m", f"Axial lift of ring {lo} from its lower flank",
               display_unit="mm", min=0.0, max=2e-3),
        input_(f"T_oil{r.own}", T, "K", f"Oil temperature (land {k}'s piston temperature)",
               display_unit="degC",
               min=250.0, max=700.0),
        input_("omega", 2000.0 * math.pi / 30.0, "rad/s", "Engine speed (a settle takes the "
               "inputs of the last 4 pi / omega)", display_unit="rpm", min=1.0, max=2000.0),
        input_("settle", False, None, "On its rising edge the land takes the periodic state of "
               "the inputs of its last engine cycle (physics.land_settle), booked in m_settled"),
        *(input_(name, 0.0, "kg/s", text, display_unit="g/h", min=0.0, max=1.0)
          for name, _, text in r.inflows),
    )
    outs = (
        output(f"m_oil_land{k}", "kg", f"Oil on land {k}", display_unit="g"),
        output("mdot_supplied", "kg/s", "Oil supplied to the land (step mean)", **_FLOW),
        output("mdot_release", "kg/s", "Oil released to the lower region (gap + groove)", **_FLOW),
        output(f"mdot_release_gap{lo}", "kg/s", f"Oil released through ring {lo}'s gap", **_FLOW),
        output(f"mdot_release_groove{lo}", "kg/s", f"Oil released into groove {lo}", **_FLOW),
        output(r.up_rate, "kg/s", r.up_text, **_FLOW),
        output(r.up_mass, "kg", f"Oil carried up through ring {up}'s gap since t = 0", display_unit="g"),
        *((output(f"mdot_up_groove{up}", "kg/s", f"Oil the gas carries up over ring {up}'s lower "
                  f"flank into groove {up} (held there by SecondGroove, else straight on over its "
                  f"upper flank onto land {up})", **_FLOW),
           output(f"m_up_groove{up}", "kg", f"Oil carried up into groove {up} since t = 0",
                  display_unit="g")) if r.upper_flank else ()),
        output("m_released", "kg", "Oil released to the lower region since t = 0", display_unit="g"),
        output(f"m_released_gap{lo}", "kg", f"Of m_released, through ring {lo}'s gap", display_unit="g"),
        output("m_supplied", "kg", "Oil supplied to the land since t = 0", display_unit="g"),
        output("m_balance", "kg", "Land + carried up + released - supplied - initial - settled "
               "(zero)", display_unit="g"),
        output("m_settled", "kg", "Oil the settles put onto the land (in m_balance)",
               display_unit="g"),
        output("settle_cycles", None, "Exact cycles the last settle ran"),
        output("residence_time", "s", "Oil on the land over the mean supply rate (seed 000 §4.3)"),
        output("h_max", "m", "Thickest film on the land", display_unit="um"),
        output("h_mean", "m", "Mean film on the land", display_unit="um"),
        output("predictor_active", None, "The trained flow field was used this step", type_=bool),
        *(output(f"h_{half}{k}", "m", f"Mean film, {half} half of the land, sector {k} "
                 f"({(k - 1) * 360 // N_SECTORS}-{k * 360 // N_SECTORS} deg)", display_unit="um")
          for half in ("upper", "lower") for k in range(1, N_SECTORS + 1)),
    )
    return params + ins + outs


_SECTOR_NAMES = tuple(tuple(f"h_{half}{k}" for k in range(1, N_SECTORS + 1))
                      for half in ("upper", "lower"))


class LandOil(RingSlave):
    """Oil film on a piston land: supply, gas- and inertia-driven transport, release, the
    oil carried up through the upper gap (its :class:`LandRole` ``role`` names which)."""

    role: LandRole = SECOND
    default_experiment_times = (0.0, 0.06, 1.0 / 12000.0)
    shared_state = ("land", "weights", "predictor", "oil", "fields")

    def _role(self, name: str):
        """A role's variable by its name on the second land's unit (``h_land2`` is
        ``h_land3`` on the third's; see :meth:`_name`)."""
        return getattr(self, self._name(name))

    def _name(self, name: str) -> str:
        return self.role.names.get(name, name)

    def check_parameters(self):
        problems = oil_problems(self)
        chamfers = self._role("chamfer_top") + self._role("chamfer_bottom")
        if chamfers >= self._role("h_land2"):
            problems.append(f"{self._name('chamfer_top')} + {self._name('chamfer_bottom')} = "
                            f"{chamfers:g} m must be below {self._name('h_land2')} = "
                            f"{self._role('h_land2'):g} m")
        if self._predicting() and not self._weights_path().is_file():
            problems.append(f"use_predictor = true but the weights {self._weights_path()} are "
                            f"missing (run `ringfmu train-flowfield`)")
        return problems

    def _predicting(self) -> bool:
        return self.role.predictor and bool(self.use_predictor)

    def _weights_path(self) -> Path:
        """The FMU's resources; outside an FMU (in-process use) the repository's models/."""
        if self.resources and (Path(self.resources) / WEIGHTS).is_file():
            return Path(self.resources) / WEIGHTS
        return MODELS / WEIGHTS

    def _widths(self):
        return self._role("gap_width1"), self._role("gap_width2"), self.streak_width

    def setup(self):
        section = CrossSection(self._role("h_land2"), self._role("c_land2"),
                               self._role("chamfer_top"), self._role("chamfer_bottom"))
        try:
            nx = land_oil.land_cells(self.nx, math.pi * self.bore, self._widths())
        except ValueError as err:
            raise FmiError(str(err)) from err
        self.land = land_oil.Land(math.pi * self.bore, section, nx, int(self.ny))
        self.weights = land_oil.row_weights(self.land)
        self.predictor = None
        if self._predicting():
            from ...physics.flow_predictor import FlowPredictor
            self.predictor = FlowPredictor(self._weights_path())
        self.fields = hybrid_flow.FieldMemo(self.land, self.weights, self.predictor)
        self.oil = make_oil(self)
        self.film = land_oil.initial_state(self.land, self.h_land_initial)
        self._used = False
        self._record, self._recorded, self._settle_before, self._settle_cycles = [], 0.0, False, 0
        edges = np.linspace(0, self.land.nx, N_SECTORS + 1).round().astype(int)
        self._sectors = edges[:-1], np.diff(edges)
        #: the inputs a step's drive is made of, recorded over the last cycle for a settle
        self._drive_inputs = (tuple(self._name(n) for n in DRIVE_INPUTS)
                              + tuple(name for name, _, _ in self.role.inflows))

    def _drive(self, values):
        v = dict(zip(DRIVE_INPUTS, values))
        x = lambda phi: phi / 360.0 * self.land.circumference
        flows = hybrid_flow.LandFlows(*(v[k] for k in DRIVE_INPUTS[:7]))
        inflow = [0.0, 0.0, 0.0, 0.0]
        for (_, where, _), value in zip(self.role.inflows, values[len(DRIVE_INPUTS):]):
            inflow[where] = value
        return hybrid_flow.drive_for(
            self.land, self.weights, self.predictor, flows, self.oil, v["T_oil"], v["a_p"],
            v["mdot_supply"], x(v["phi_supply"]), x(v["phi_gap1"]), x(v["phi_gap2"]),
            self._widths(), 1.0 - v["lift2"] / self._role("clearance2"), self.fields,
            min(v["mdot_supply_streak"], v["mdot_supply"]), tuple(inflow[:3]), self.role.upper_flank,
            inflow[3])

    def step(self, t, h):
        if self.mdot_supply_streak > self.mdot_supply * (1.0 + 1e-9) + 1e-30:
            raise FmiError(f"mdot_supply_streak = {self.mdot_supply_streak:g} kg/s exceeds "
                           f"mdot_supply = {self.mdot_supply:g} kg/s, of which it is a part; valid "
                           f"range [0, mdot_supply]")
        lift, clearance = self._role("lift2"), self._role("clearance2")
        if lift > clearance * (1.0 + 1e-9):
            raise FmiError(f"{self._name('lift2')} = {lift:g} m exceeds {self._name('clearance2')} "
                           f"= {clearance:g} m; valid range [0, {clearance:g}] m")
        if self.settle and not self._settle_before:
            self._settle(t)
        self._settle_before = bool(self.settle)
        values = tuple(float(getattr(self, k)) for k in self._drive_inputs)
        drive, used = self._drive(values)
        try:
            self.film = land_oil.step(self.land, self.film, drive, h)
        except ValueError as err:
            raise FmiError(f"oil transport on land {self.role.k} at t = {t + h:g} s: {err}") from err
        self._used = used
        period = 4.0 * math.pi / self.omega
        self._recorded = last_cycle.keep(self._record, self._recorded, h, values, period)

    def _settle(self, t):
        """The land's periodic state under the inputs of the last cycle (4 pi / omega)."""
        from ...physics import land_settle

        values, dts = last_cycle.recorded(self._record, self._recorded, 4.0 * math.pi / self.omega,
                                          f"land {self.role.k}", t)
        drives = [self._drive(v)[0] for v in values]
        try:
            state, report = land_settle.settle(self.land, self.film, drives, dts, self.settle_tol)
        except ValueError as err:
            raise FmiError(f"settle of land {self.role.k} at t = {t:g} s: {err}") from err
        if not report.converged:
            raise FmiError(f"settle of land {self.role.k} at t = {t:g} s: the land's oil did not repeat within settle_tol "
                           f"= {self.settle_tol:g} after {report.cycles} cycles (change of its oil "
                           f"{report.imbalance:.3g} of the supply, of its film {report.repeat:.3g});"
                           f" valid: inputs that repeat each cycle, or a larger settle_tol")
        # the film of the periodic state; what passed in the solve's cycles is not this run's
        added = land_oil.volume(self.land, state) - land_oil.volume(self.land, self.film)
        self.film = replace(self.film, h=state.h, settled=self.film.settled + added)
        self._settle_cycles = report.cycles

    def compute_outputs(self):
        rho = self.oil.rho0
        rates = self.film.extra.get("rates", np.zeros(5)) * rho
        for name, rate in zip(("mdot_loc_gap1", "mdot_release_gap2", "mdot_release_groove2"),
                              rates[1:].tolist()):
            setattr(self, self._name(name), rate)
        self.mdot_release, self.mdot_supplied = float(rates[2] + rates[3]), float(rates[0])
        f = self.film
        starts, widths = self._sectors
        total, top, means = land_kernel.summary(f.h, starts, widths, self.land.ny // 2)
        volume = total * self.land.dx * self.land.dy
        setattr(self, self._name("m_oil_land2"), volume * rho)
        setattr(self, self._name("m_loc"), f.loc * rho)
        self.m_supplied = f.supplied * rho
        self.m_released = (f.released_gap + f.released_groove) * rho
        setattr(self, f"m_released_gap{self.role.k}", f.released_gap * rho)
        if self.role.upper_flank:
            up = self.role.k - 1
            setattr(self, f"mdot_up_groove{up}", float(rates[4]))
            setattr(self, f"m_up_groove{up}", f.up_groove * rho)
        self.m_balance = land_oil.balance(self.land, f, volume) * rho
        self.m_settled, self.settle_cycles = f.settled * rho, float(self._settle_cycles)
        mean_supply = self.m_supplied / f.time if f.time > 0 else 0.0
        self.residence_time = volume * rho / mean_supply if mean_supply > 0 else 0.0
        self.h_max, self.h_mean = top, total / f.h.size
        self.predictor_active = bool(self._used)
        for names, row in zip(_SECTOR_NAMES, means.tolist()):
            for name, v in zip(names, row):
                setattr(self, name, v)


#: the second land's names of what a step's drive is made of (each role has its own)
DRIVE_INPUTS = ("mdot_gap1", "mdot_gap2", "mdot_lower1", "mdot_upper2", "p_crown", "p_land2",
                "T_gas_land2", "a_p", "mdot_supply", "mdot_supply_streak", "phi_supply",
                "phi_gap1", "phi_gap2", "lift2", "T_oil")


class OilTransport(LandOil):
    """Oil film on the second land: supply, gas- and inertia-driven transport, release, LOC."""

    description = ("Oil transport on the second land (seed 000 Eq. 10-17) with the hybrid gas "
                   "flow model: pressure-driven (Eq. 6) and a trained flow field near the top "
                   "ring gap (Fig. 10)")
    role = SECOND
    interface = _interface(SECOND)
    resource_files = (WEIGHTS,)


class ThirdLand(LandOil):
    """Oil film on the third land: the second ring's down-scraping and the second land's
    oil through its gap in, release through the oil ring's gap and into its groove, and
    up through the second ring's gap when the gas flows up."""

    description = ("Oil transport on the third land (seed 000 Eq. 10-17, pressure-driven gas "
                   "flow of Eq. 6): the path past the second ring through its gap")
    role = THIRD
    interface = _interface(THIRD)
