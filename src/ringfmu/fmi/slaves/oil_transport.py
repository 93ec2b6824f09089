"""OilTransport unit: oil on the second land, moved by gas shear and inertia.

Physics: :mod:`ringfmu.physics.land_oil` (film mass balance of seed 000 Eq. 16-17 with
the Couette-Poiseuille and inertia fluxes of Eq. 10-15), :mod:`ringfmu.physics.hybrid_flow`
(pressure-driven gas flow of Eq. 6 away from the gaps, the trained flow-field predictor
of Fig. 10 around the top ring gap), weights from the FMU's resources
(``flowfield.npz``, exported by ``ringfmu train-flowfield``; numpy inference, no torch).

Defaults: the second land of the GasNetwork unit (6 mm high, 0.30 mm clearance, 0.3 mm
chamfers, 460 K), the top ring's hot end gap 0.45 mm, the gap positions of RingDynamics
(0, 120 deg; oil supplied at the oil ring gap, 240 deg), SAE 10W40.
"""
from __future__ import annotations

import math
from dataclasses import replace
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


def _interface():
    params = (
        BORE,
        parameter("h_land2", 6.0e-3, "m", "Axial height of the second land", display_unit="mm",
                  min=1e-3, max=0.05),
        parameter("c_land2", 0.30e-3, "m", "Radial piston-to-liner clearance of the second land",
                  display_unit="mm", min=2e-5, max=5e-3),
        parameter("chamfer_top", 0.3e-3, "m", "45-degree chamfer at the top ring groove's lower edge",
                  display_unit="mm", min=0.0, max=3e-3),
        parameter("chamfer_bottom", 0.3e-3, "m", "45-degree chamfer at the second ring groove's "
                  "upper edge", display_unit="mm", min=0.0, max=3e-3),
        parameter("gap_width1", 0.45e-3, "m", "Hot end gap of the top ring (width of the gap jet)",
                  display_unit="mm", min=1e-5, max=0.01),
        parameter("gap_width2", 0.7e-3, "m", "Hot end gap of the second ring (the width the "
                  "land releases oil and gas through)", display_unit="mm", min=1e-5, max=0.01),
        parameter("streak_width", 0.5e-3, "m", "Width of the streak's supply (the oil control "
                  "ring's hot end gap)", display_unit="mm", min=0.0, max=0.01),
        parameter("clearance2", 0.30e-3, "m", "Axial clearance of the second ring in its groove",
                  display_unit="mm", min=1e-6, max=2e-3),
        *OIL,
        parameter("h_land_initial", 0.0, "m", "Initial oil film on the land", display_unit="um",
                  min=0.0, max=1e-4),
        parameter("nx", 0, None, "Cells around the land; 0: two across the narrowest of the "
                  "gaps and the streak, none under 0.1 mm (land_oil.cells_for)", min=0,
                  max=land_oil.MAX_CELLS),
        parameter("ny", 12, None, "Cells along the land", min=2, max=200),
        parameter("use_predictor", True, None, "Use the trained flow field around the top "
                  "ring gap (else the pressure-driven model everywhere)"),
        parameter("settle_tol", 1e-3, None, "A settle (input settle) stops when one cycle changes "
                  "the land's oil by at most this share of its supply and the film by this share "
                  "of itself", min=1e-8, max=0.1),
    )
    flow = dict(min=-1.0, max=1.0)
    ins = (
        input_("mdot_gap1", 0.0, "kg/s", "Gas through the top ring gap, + toward the crankcase",
               **flow),
        input_("mdot_gap2", 0.0, "kg/s", "Gas through the second ring gap, + toward the crankcase",
               **flow),
        input_("mdot_lower1", 0.0, "kg/s", "Gas from groove 1 under the top ring onto the land",
               **flow),
        input_("mdot_upper2", 0.0, "kg/s", "Gas from the land over the second ring into groove 2",
               **flow),
        input_("p_crown", 1e5, "Pa", "Gas pressure above the top ring", display_unit="bar",
               min=1.0, max=1e9),
        input_("p_land2", 1e5, "Pa", "Gas pressure on the second land", display_unit="bar",
               min=1.0, max=1e9),
        input_("T_gas_land2", 450.0, "K", "Gas temperature on the second land", min=200.0,
               max=2000.0),
        input_("a_p", 0.0, "m/s2", "Piston acceleration, + toward the crankcase", min=-1e6, max=1e6),
        input_("mdot_supply", 0.0, "kg/s", "Oil onto the land (top ring down-scraping)",
               display_unit="g/h", min=0.0, max=1.0),
        input_("mdot_supply_streak", 0.0, "kg/s", "Part of mdot_supply from the streak behind the "
               "oil ring gap: it enters at phi_supply, the rest evenly around the land",
               display_unit="g/h", min=0.0, max=1.0),
        input_("phi_supply", 240.0, "deg", "Circumferential position of the streak's supply (oil ring gap)",
               min=-360.0, max=720.0),
        input_("phi_gap1", 0.0, "deg", "Circumferential position of the top ring gap",
               min=-360.0, max=720.0),
        input_("phi_gap2", 120.0, "deg", "Circumferential position of the second ring gap",
               min=-360.0, max=720.0),
        input_("lift2", 0.0, "m", "Axial lift of the second ring from its lower flank",
               display_unit="mm", min=0.0, max=2e-3),
        input_("T_oil", 460.0, "K", "Oil (piston land) temperature", display_unit="degC",
               min=250.0, max=700.0),
        input_("omega", 2000.0 * math.pi / 30.0, "rad/s", "Engine speed (a settle takes the "
               "inputs of the last 4 pi / omega)", display_unit="rpm", min=1.0, max=2000.0),
        input_("settle", False, None, "On its rising edge the land takes the periodic state of "
               "the inputs of its last engine cycle (physics.land_settle), booked in m_settled"),
    )
    outs = (
        output("m_oil_land2", "kg", "Oil on the second land", display_unit="g"),
        output("mdot_supplied", "kg/s", "Oil supplied to the land (step mean)", **_FLOW),
        output("mdot_release", "kg/s", "Oil released to the lower region (gap + groove)", **_FLOW),
        output("mdot_release_gap2", "kg/s", "Oil released through the second ring gap", **_FLOW),
        output("mdot_release_groove2", "kg/s", "Oil released into groove 2", **_FLOW),
        output("mdot_loc_gap1", "kg/s", "LOC: oil carried up through the top ring gap", **_FLOW),
        output("m_loc", "kg", "Oil carried up through the top ring gap since t = 0", display_unit="g"),
        output("m_released", "kg", "Oil released to the lower region since t = 0", display_unit="g"),
        output("m_supplied", "kg", "Oil supplied to the land since t = 0", display_unit="g"),
        output("m_balance", "kg", "Land + LOC + released - supplied - initial - settled (zero)",
               display_unit="g"),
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


class OilTransport(RingSlave):
    """Oil film on the second land: supply, gas- and inertia-driven transport, release, LOC."""

    description = ("Oil transport on the second land (seed 000 Eq. 10-17) with the hybrid gas "
                   "flow model: pressure-driven (Eq. 6) and a trained flow field near the top "
                   "ring gap (Fig. 10)")
    default_experiment_times = (0.0, 0.06, 1.0 / 12000.0)
    interface = _interface()
    shared_state = ("land", "weights", "predictor", "oil", "fields")
    resource_files = (WEIGHTS,)

    def check_parameters(self):
        problems = oil_problems(self)
        if self.chamfer_top + self.chamfer_bottom >= self.h_land2:
            problems.append(f"chamfer_top + chamfer_bottom = {self.chamfer_top + self.chamfer_bottom:g}"
                            f" m must be below h_land2 = {self.h_land2:g} m")
        if self.use_predictor and not self._weights_path().is_file():
            problems.append(f"use_predictor = true but the weights {self._weights_path()} are "
                            f"missing (run `ringfmu train-flowfield`)")
        return problems

    def _weights_path(self) -> Path:
        """The FMU's resources; outside an FMU (in-process use) the repository's models/."""
        if self.resources and (Path(self.resources) / WEIGHTS).is_file():
            return Path(self.resources) / WEIGHTS
        return MODELS / WEIGHTS

    def setup(self):
        section = CrossSection(self.h_land2, self.c_land2, self.chamfer_top, self.chamfer_bottom)
        try:
            nx = land_oil.land_cells(self.nx, math.pi * self.bore,
                                     (self.gap_width1, self.gap_width2, self.streak_width))
        except ValueError as err:
            raise FmiError(str(err)) from err
        self.land = land_oil.Land(math.pi * self.bore, section, nx, int(self.ny))
        self.weights = land_oil.row_weights(self.land)
        self.predictor = None
        if self.use_predictor:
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
    DRIVE_INPUTS = ("mdot_gap1", "mdot_gap2", "mdot_lower1", "mdot_upper2", "p_crown", "p_land2",
                    "T_gas_land2", "a_p", "mdot_supply", "mdot_supply_streak", "phi_supply",
                    "phi_gap1", "phi_gap2", "lift2", "T_oil")

    def _drive(self, values):
        v = dict(zip(self.DRIVE_INPUTS, values))
        x = lambda phi: phi / 360.0 * self.land.circumference
        flows = hybrid_flow.LandFlows(*(v[k] for k in self.DRIVE_INPUTS[:7]))
        return hybrid_flow.drive_for(
            self.land, self.weights, self.predictor, flows, self.oil, v["T_oil"], v["a_p"],
            v["mdot_supply"], x(v["phi_supply"]), x(v["phi_gap1"]), x(v["phi_gap2"]),
            (self.gap_width1, self.gap_width2, self.streak_width),
            1.0 - v["lift2"] / self.clearance2, self.fields,
            min(v["mdot_supply_streak"], v["mdot_supply"]))

    def step(self, t, h):
        if self.mdot_supply_streak > self.mdot_supply * (1.0 + 1e-9) + 1e-30:
            raise FmiError(f"mdot_supply_streak = {self.mdot_supply_streak:g} kg/s exceeds "
                           f"mdot_supply = {self.mdot_supply:g} kg/s, of which it is a part; valid "
                           f"range [0, mdot_supply]")
        if self.lift2 > self.clearance2 * (1.0 + 1e-9):
            raise FmiError(f"lift2 = {self.lift2:g} m exceeds clearance2 = {self.clearance2:g} m; "
                           f"valid range [0, {self.clearance2:g}] m")
        if self.settle and not self._settle_before:
            self._settle(t)
        self._settle_before = bool(self.settle)
        values = tuple(float(getattr(self, k)) for k in self.DRIVE_INPUTS)
        drive, used = self._drive(values)
        try:
            self.film = land_oil.step(self.land, self.film, drive, h)
        except ValueError as err:
            raise FmiError(f"oil transport at t = {t + h:g} s: {err}") from err
        self._used = used
        period = 4.0 * math.pi / self.omega
        self._recorded = last_cycle.keep(self._record, self._recorded, h, values, period)

    def _settle(self, t):
        """The land's periodic state under the inputs of the last cycle (4 pi / omega)."""
        from ...physics import land_settle

        period = 4.0 * math.pi / self.omega
        recorded = self._recorded
        if not last_cycle.covers(self._recorded, period):
            raise FmiError(f"settle at t = {t:g} s: the unit has stepped {recorded:g} s of the "
                           f"engine cycle it settles over, 4 pi / omega = {period:g} s; valid: a "
                           f"rising edge after at least one whole cycle")
        drives = [self._drive(values)[0] for _, values in self._record]
        try:
            state, report = land_settle.settle(self.land, self.film, drives,
                                               [dt for dt, _ in self._record], self.settle_tol)
        except ValueError as err:
            raise FmiError(f"settle at t = {t:g} s: {err}") from err
        if not report.converged:
            raise FmiError(f"settle at t = {t:g} s: the land's oil did not repeat within settle_tol "
                           f"= {self.settle_tol:g} after {report.cycles} cycles (change of its oil "
                           f"{report.imbalance:.3g} of the supply, of its film {report.repeat:.3g});"
                           f" valid: inputs that repeat each cycle, or a larger settle_tol")
        # the film of the periodic state; what passed in the solve's cycles is not this run's
        added = land_oil.volume(self.land, state) - land_oil.volume(self.land, self.film)
        self.film = replace(self.film, h=state.h, settled=self.film.settled + added)
        self._settle_cycles = report.cycles

    def compute_outputs(self):
        rho = self.oil.rho0
        rates = self.film.extra.get("rates", np.zeros(4)) * rho
        self.mdot_loc_gap1, self.mdot_release_gap2, self.mdot_release_groove2 = (
            float(rates[1]), float(rates[2]), float(rates[3]))
        self.mdot_release, self.mdot_supplied = float(rates[2] + rates[3]), float(rates[0])
        f = self.film
        starts, widths = self._sectors
        total, top, means = land_kernel.summary(f.h, starts, widths, self.land.ny // 2)
        volume = total * self.land.dx * self.land.dy
        self.m_oil_land2 = volume * rho
        self.m_loc, self.m_supplied = f.loc * rho, f.supplied * rho
        self.m_released = (f.released_gap + f.released_groove) * rho
        self.m_balance = land_oil.balance(self.land, f, volume) * rho
        self.m_settled, self.settle_cycles = f.settled * rho, float(self._settle_cycles)
        mean_supply = self.m_supplied / f.time if f.time > 0 else 0.0
        self.residence_time = self.m_oil_land2 / mean_supply if mean_supply > 0 else 0.0
        self.h_max, self.h_mean = top, total / f.h.size
        self.predictor_active = bool(self._used)
        for names, row in zip(_SECTOR_NAMES, means.tolist()):
            for name, v in zip(names, row):
                setattr(self, name, v)
