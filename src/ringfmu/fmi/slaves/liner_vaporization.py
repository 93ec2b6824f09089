"""LinerVaporization unit: multi-species oil evaporation from the exposed liner.

Physics: :mod:`ringfmu.physics.liner_vapor` (seed 000 §3.5, Eq. 18-24; species data from
the `chemicals` library).  Below the oil control ring's TDC the film is laid anew each
time that ring passes (RingLinerLubrication's film, 5 um by default as in seed 000
§4.2); above it (the dry region) only the top ring's gap vortex leaves oil, in a sector
that turns with the top ring (seed 000 Fig. 14).

Defaults chosen here (no composition is published in the seeds): a base oil as six
n-alkanes from C22 to C36 (mole fractions 2, 8, 25, 30, 25, 10 %), light ends the
size of a 10W base stock's (Noack-type volatility; `chemicals` lacks consistent data for
C34, C38 and C40 and such species are refused); liner 180 degC at the top ring's
TDC falling to 120 degC at the bottom of the stroke (as RingLinerLubrication); vortex
sector 12 deg, 1 um left by a flooded top ring in it.
"""
from __future__ import annotations

import math

import numpy as np

from ...physics import liner_vapor as lv
from ...physics import oil as oil_props
from ...physics import woschni
from ..interface import FmiError, input_, output, parameter
from ..slave import RingSlave
from .crank_kinematics import BORE
from .oil_params import OIL, make_oil, oil_problems
from .species_params import N_SPECIES, SPECIES, species_data, species_problems

N_LINER_IN = 8  # RingLinerLubrication's h_liner1..8


def _interface():
    params = (
        BORE,
        parameter("stroke", 0.1049, "m", "Stroke", display_unit="mm", min=1e-3, max=5.0),
        parameter("z_ocr", 18.0e-3, "m", "Oil control ring below the top ring (its TDC bounds "
                  "the dry region)", display_unit="mm", min=1e-4, max=0.3),
        parameter("T_liner_top", 453.15, "K", "Liner temperature at the top ring's TDC",
                  display_unit="degC", min=250.0, max=800.0),
        parameter("T_liner_bdc1", 393.15, "K", "Liner temperature at the top ring's BDC (z = stroke)",
                  display_unit="degC", min=250.0, max=800.0),
        *SPECIES,
        *OIL,
        parameter("h_vortex", 1e-6, "m", "Film a flooded top ring leaves in its gap vortex",
                  display_unit="um", min=0.0, max=1e-4),
        parameter("vortex_width", 12.0, "deg", "Circumferential width of the gap vortex region",
                  min=0.0, max=360.0),
        parameter("phi_gap1", 0.0, "deg", "Top ring gap position at t = 0", min=-360.0, max=720.0),
        parameter("n_stroke_nodes", 80, None, "Liner nodes over the stroke", min=10, max=5000),
    )
    ins = (
        input_("p_cyl", 1e5, "Pa", "Cylinder pressure", display_unit="bar", min=1.0, max=1e9),
        input_("T_gas", 800.0, "K", "Cylinder gas temperature", min=100.0, max=5000.0),
        input_("w_gas", 16.0, "m/s", "Woschni characteristic gas velocity (EngineCycle)",
               min=0.0, max=1e3),
        input_("x_p", 0.0, "m", "Piston position below TDC", display_unit="mm", min=0.0, max=5.0),
        input_("omega", 2000.0 * math.pi / 30.0, "rad/s", "Engine speed", display_unit="rpm",
               min=1.0, max=2000.0),
        input_("ring_speed", 0.0, "rad/s", "Rotation speed of the top ring in its groove",
               display_unit="rpm", min=-1e3, max=1e3),
        *(input_(f"h_liner{k}", 5e-6, "m", f"Film the oil control ring leaves at z = ({k} - 1/2) "
                 f"stroke / {N_LINER_IN}", display_unit="um", min=0.0, max=1e-3)
          for k in range(1, N_LINER_IN + 1)),
    )
    flow = dict(display_unit="g/h")
    outs = (
        output("mdot_vap", "kg/s", "Evaporation rate, whole liner", **flow),
        output("mdot_vap_below", "kg/s", "Evaporation below the dry region", **flow),
        output("mdot_vap_dry", "kg/s", "Evaporation in the dry region", **flow),
        *(output(f"mdot_vap{k}", "kg/s", f"Evaporation of species {k}", **flow)
          for k in range(1, N_SPECIES + 1)),
        output("mdot_vap_cycle", "kg/s", "Mean evaporation over the last complete cycle", **flow),
        output("m_vap", "kg", "Oil evaporated since t = 0", display_unit="g"),
        output("m_film", "kg", "Oil on the liner", display_unit="g"),
        output("m_balance", "kg", "Film + evaporated + taken back - laid (zero)", display_unit="g"),
        *(output(f"y_ocr{k}", None, f"Mass fraction of species {k} in the film at the oil "
                 f"control ring's TDC") for k in range(1, N_SPECIES + 1)),
    )
    return params + ins + outs


class LinerVaporization(RingSlave):
    """Multi-species evaporation of the liner film: below and within the dry region."""

    description = ("Liner oil vaporization (seed 000 Eq. 18-24): Woschni heat transfer, "
                   "Chilton-Colburn mass transfer, Raoult + Antoine, several pseudo-species")
    default_experiment_times = (0.0, 0.06, 1.0 / 12000.0)
    interface = _interface()
    shared_state = ("liner", "species_data", "fresh")

    def check_parameters(self):
        return oil_problems(self) + species_problems(self)

    def setup(self):
        self.species_data, x = species_data(self)
        oil = make_oil(self)
        rho = float(oil_props.density(oil, 0.5 * (self.T_liner_top + self.T_liner_bdc1)))
        self.fresh = rho * lv.mass_fractions(self.species_data, x)  # [kg/m^3] of each species
        self.liner = lv.make_liner(self.stroke, self.z_ocr, self.T_liner_top, self.T_liner_bdc1,
                                   math.pi * self.bore, n_z=int(self.n_stroke_nodes))
        self.state = lv.initial_vapor_state(self.liner, len(x))
        self._x, self._t, self._phi = self.x_p, 0.0, self.phi_gap1
        self._cycle = (0.0, 0.0, 0.0)  # start time, evaporated at start, last cycle mean
        self._rates = np.zeros((2, len(x)))

    def step(self, t, h):
        h_in = np.array([getattr(self, f"h_liner{k}") for k in range(1, N_LINER_IN + 1)])
        z_in = (np.arange(N_LINER_IN) + 0.5) * self.stroke / N_LINER_IN
        h_below = np.interp(self.liner.z, z_in, h_in)
        phi = self._phi + math.degrees(self.ring_speed * h)
        new = lv.vapor_step(self.liner, self.state, self.species_data, self.fresh, h_below,
                            self.h_vortex, self._x, self.x_p, self.z_ocr, phi, self.vortex_width,
                            self._woschni(), self.p_cyl, h)
        if not np.all(np.isfinite(new.evap_below)):
            raise FmiError(f"evaporation became non-finite at p_cyl = {self.p_cyl:g} Pa")
        self._rates = np.array([new.evap_below - self.state.evap_below,
                                new.evap_dry - self.state.evap_dry]) / h
        self.state, self._x, self._phi, self._t = new, self.x_p, phi, t + h
        start, m0, last = self._cycle
        period = 4.0 * math.pi / self.omega
        m = float((new.evap_below + new.evap_dry).sum())
        if self._t - start >= period * (1.0 - 1e-9):
            self._cycle = (self._t, m, (m - m0) / (self._t - start))

    def _woschni(self):
        """Seed 000 Eq. 18 at the cylinder state [W/(m^2 K)]."""
        return float(woschni.heat_transfer_coefficient(self.bore, self.p_cyl, self.T_gas, self.w_gas))

    def compute_outputs(self):
        # a few species: plain floats (numpy calls on six values cost more than their sums)
        st = self.state
        below, dry = self._rates.tolist()
        self.mdot_vap_below, self.mdot_vap_dry = sum(below), sum(dry)
        self.mdot_vap = self.mdot_vap_below + self.mdot_vap_dry
        per = [b + d for b, d in zip(below, dry)]
        for k in range(1, N_SPECIES + 1):
            setattr(self, f"mdot_vap{k}", per[k - 1] if k <= len(per) else 0.0)
        self.mdot_vap_cycle = float(self._cycle[2])
        evap = (st.evap_below + st.evap_dry).tolist()
        film = lv.film_mass(self.liner, st).tolist()
        self.m_vap, self.m_film = sum(evap), sum(film)
        self.m_balance = sum(f + e + t - l for f, e, t, l in zip(film, evap, st.taken.tolist(),
                                                                  st.laid.tolist()))
        m = st.below[self.liner.n_dry].tolist()  # the first node below the dry region
        total = sum(m)
        for k in range(1, N_SPECIES + 1):
            setattr(self, f"y_ocr{k}", m[k - 1] / total if k <= len(m) and total > 0 else 0.0)
