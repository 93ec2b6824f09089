"""PistonSecondaryMotion unit: lateral displacement and tilt of the piston in its bore
clearance from gas, rod, inertia and a hydrodynamic skirt with asperity contact
(physics: :mod:`ringfmu.physics.piston_motion`, Li, Rohde & Ezzat 1983; Zhu et al. 1992).

Defaults: the Isuzu 4JJ1's piston (seed 003), where Isuzu publishes it, else chosen for a
95 mm light-truck diesel (no drawing of this piston is published):

* pin: 34 mm outer diameter (Isuzu KB P190 2007 workshop manual, 6A-105); bore 18 mm and
  length 76 mm (0.8 D) chosen: 0.39 kg of steel;
* piston with rings 0.70 kg: a 96 mm petrol piston weighs 0.515 kg (Chrysler 3.5 L
  service data), a diesel piston of this bore carries a deeper crown and its bowl;
  inertia 7e-4 kg m2, a solid cylinder of its diameter and length (m (3 R^2 + L^2) / 12);
  centre of gravity 8 mm above the pin (the crown's mass), on the axis;
* running clearance 20 um on the radius: half the 0.040 mm diametral piston-to-bore
  clearance service manuals give for 80-96 mm bores (0.020-0.052 mm);
* skirt from 20 mm above the pin to 24 mm below it, +-40 deg about the thrust axes, its
  barrel apex 5 mm below the pin, 30 / 15 um smaller at its top / bottom end: chosen;
* roughness: the liner's summits of seed 004 Table 4 (the rings' liner) and a composite
  rms of 1 um with a turned, coated skirt; aluminium on cast iron, E' = 48 GPa; asperity
  friction 0.17 (seed 003, as the rings).
"""
from __future__ import annotations

import math

from ...physics import oil as oil_props
from ...physics import piston_motion as pm
from ...physics import roughness
from ..interface import FmiError, input_, output, parameter
from ..slave import RingSlave
from .crank_kinematics import BORE
from .oil_params import OIL, make_oil, oil_problems

_LEN = dict(display_unit="mm", min=-1.0, max=1.0)
_E_AL_FE = roughness.composite_modulus(70e9, 0.33, 115e9, 0.26)


class PistonSecondaryMotion(RingSlave):
    """Lateral displacement and tilt of the piston; the skirt's film, contact and friction."""

    description = ("Piston secondary motion: lateral displacement and tilt of a rigid piston in "
                   "its bore clearance, hydrodynamic skirt film with asperity contact (Li, Rohde & "
                   "Ezzat 1983; Zhu et al. 1992)")
    default_experiment_times = (0.0, 0.06, 2.0 / 3.0 * 1e-4)
    interface = (
        BORE,
        parameter("pin_offset", 0.0006, "m", "Pin offset toward the thrust side (seed 003 Eq. 3)",
                  display_unit="mm", min=-0.05, max=0.05),
        parameter("m_piston", 0.70, "kg", "Piston mass with its rings", min=1e-3, max=1e3),
        parameter("m_pin", 0.39, "kg", "Pin mass (and the rod's small end, if lumped)", min=0.0, max=1e3),
        parameter("I_piston", 7e-4, "kg.m2", "Piston inertia about its centre of gravity, around "
                  "the pin axis", min=1e-8, max=1e3),
        parameter("cg_height", 8e-3, "m", "Centre of gravity above the pin axis", **_LEN),
        parameter("cg_offset", 0.0, "m", "Centre of gravity toward the thrust side of the pin", **_LEN),
        parameter("skirt_top", 20e-3, "m", "Skirt's upper end above the pin axis", **_LEN),
        parameter("skirt_bottom", -24e-3, "m", "Skirt's lower end above the pin axis (< 0: below)", **_LEN),
        parameter("skirt_arc", math.radians(40.0), "rad", "Half-angle of each skirt pad about "
                  "the thrust axes", display_unit="deg", min=math.radians(1.0), max=math.radians(89.0)),
        parameter("clearance", 20e-6, "m", "Radial clearance at the skirt's barrel apex",
                  display_unit="um", min=1e-7, max=1e-3),
        parameter("apex", -5e-3, "m", "Height of the skirt's barrel apex above the pin axis", **_LEN),
        parameter("drop_top", 30e-6, "m", "Barrel drop at the skirt's upper end", display_unit="um",
                  min=0.0, max=1e-3),
        parameter("drop_bottom", 15e-6, "m", "Barrel drop at the skirt's lower end",
                  display_unit="um", min=0.0, max=1e-3),
        *(parameter(f"y_ring{i}", y, "m", f"Height of ring {i}'s centre above the pin axis", **_LEN)
          for i, y in ((1, 38.6e-3), (2, 30.3e-3), (3, 22.8e-3))),
        *OIL,
        parameter("T_skirt", 425.0, "K", "Oil temperature in the skirt's film", display_unit="degC",
                  min=250.0, max=700.0),
        parameter("sigma_skirt", 1e-6, "m", "Composite rms roughness of skirt and liner",
                  display_unit="um", min=1e-9, max=1e-4),
        parameter("eta_skirt", 1.114e12, "1/m2", "Asperity summit density (seed 004 Table 4)", min=1e6, max=1e16),
        parameter("summit_radius_skirt", 0.2e-6, "m", "Asperity summit radius (seed 004 Table 4)",
                  display_unit="um", min=1e-9, max=1e-2),
        parameter("E_skirt", _E_AL_FE, "Pa", "Composite elastic modulus E' (aluminium on "
                  "cast iron)", min=1e6, max=1e13),
        parameter("zeta_skirt", 0.17, None, "Asperity friction coefficient (seed 003)", min=0.0, max=1.0),
        parameter("p_case", 1e5, "Pa", "Crankcase pressure under the piston", display_unit="bar",
                  min=0.0, max=1e7),
        parameter("dt_max", 5e-5, "s", "Longest sub-step of the motion", min=1e-8, max=1e-2),
        parameter("n_axial", 21, None, "Film nodes along the skirt", min=5, max=201),
        parameter("n_arc", 11, None, "Film nodes across each pad", min=5, max=201),
        input_("p_cyl", 1e5, "Pa", "Cylinder pressure", display_unit="bar", min=0.0, max=1e9),
        input_("a_p", 0.0, "m/s2", "Piston acceleration, + toward the crankcase (CrankKinematics)",
               min=-1e7, max=1e7),
        input_("v_p", 0.0, "m/s", "Piston velocity, + toward the crankcase (CrankKinematics)",
               min=-1e3, max=1e3),
        input_("beta_rod", 0.0, "rad", "Connecting-rod angle (CrankKinematics beta)",
               display_unit="deg", min=-1.5, max=1.5),
        *(input_(f"F_fric{i}", 0.0, "N/m", f"Friction on ring {i}, + toward the crankcase",
                 min=-1e7, max=1e7) for i in (1, 2, 3)),
        output("e", "m", "Lateral displacement of the piston's axis at the pin, + toward thrust",
               display_unit="um"),
        output("tilt", "rad", "Piston tilt about the pin, + turns the crown toward thrust",
               display_unit="deg"),
        output("e_skirt_top", "m", "Lateral displacement at the skirt's upper end", display_unit="um"),
        output("e_skirt_bottom", "m", "Lateral displacement at the skirt's lower end", display_unit="um"),
        *(output(f"e_ring{i}", "m", f"Lateral displacement at ring {i}'s groove, + toward thrust",
                 display_unit="um") for i in (1, 2, 3)),
        output("F_rod", "N", "Side force of the connecting rod on the pin, + toward thrust"),
        output("F_thrust", "N", "Normal load the thrust side of the skirt carries (film + asperities)"),
        output("F_anti", "N", "Normal load the anti-thrust side of the skirt carries"),
        output("W_asperity", "N", "Asperity load on both sides of the skirt"),
        output("h_min_thrust", "m", "Least film on the thrust side", display_unit="um"),
        output("h_min_anti", "m", "Least film on the anti-thrust side", display_unit="um"),
        output("F_fric_skirt", "N", "Skirt friction on the piston, + toward the crankcase"),
        output("P_fric_skirt", "W", "Skirt friction power"),
    )
    shared_state = ("_skirt",)

    def check_parameters(self):
        out = oil_problems(self)
        if not self.skirt_bottom < self.apex < self.skirt_top:
            out.append(f"apex = {self.apex:g} m must lie inside the skirt, between skirt_bottom = "
                       f"{self.skirt_bottom:g} m and skirt_top = {self.skirt_top:g} m")
        return out

    def setup(self):
        mu = float(oil_props.viscosity(make_oil(self), self.T_skirt))
        piston = pm.Piston(
            bore=self.bore, pin_offset=self.pin_offset, m_piston=self.m_piston, m_pin=self.m_pin,
            inertia=self.I_piston, cg_height=self.cg_height, cg_offset=self.cg_offset,
            skirt_top=self.skirt_top, skirt_bottom=self.skirt_bottom, skirt_arc=self.skirt_arc,
            clearance=self.clearance, apex=self.apex, drop_top=self.drop_top,
            drop_bottom=self.drop_bottom, mu=mu, sigma=self.sigma_skirt,
            asperity=roughness.asperity_prefactor(self.sigma_skirt, self.eta_skirt,
                                                  self.summit_radius_skirt, self.E_skirt),
            zeta=self.zeta_skirt, n_axial=int(self.n_axial), n_arc=int(self.n_arc))
        self._skirt = pm.Skirt(piston)
        self._motion = (0.0, 0.0, 0.0, 0.0)
        self._pads = {1: [0.0] * 16, -1: [0.0] * 16}
        self._F_rod = 0.0

    def step(self, t, h):
        rings = sum((self.F_fric1, self.F_fric2, self.F_fric3)) * math.pi * self.bore
        loads = pm.Loads(self.p_cyl, self.p_case, self.a_p, self.v_p, self.beta_rod, rings)
        try:
            s, pads, skirt_axial, _ = pm.advance(self._skirt, pm.State(*self._motion), loads, h,
                                                 self.dt_max)
        except RuntimeError as err:
            raise FmiError(f"step at t = {t:g} s with p_cyl = {self.p_cyl:g} Pa, beta_rod = "
                           f"{self.beta_rod:g} rad, a_p = {self.a_p:g} m/s2: {err}") from err
        self._motion = (s.e, s.beta, s.e_dot, s.beta_dot)
        self._pads = {k: [float(x) for x in v] for k, v in pads.items()}
        self._F_rod = float(pm.external(self._skirt.piston, loads, skirt_axial)[0])

    def compute_outputs(self):
        e, beta = self._motion[:2]
        self.e, self.tilt = e, beta
        self.e_skirt_top = e + self.skirt_top * beta
        self.e_skirt_bottom = e + self.skirt_bottom * beta
        for i in (1, 2, 3):
            setattr(self, f"e_ring{i}", e + getattr(self, f"y_ring{i}") * beta)
        thrust, anti = self._pads[1], self._pads[-1]
        self.F_rod = self._F_rod
        self.F_thrust, self.F_anti = -thrust[0], anti[0]
        self.W_asperity = thrust[12] + anti[12]
        self.h_min_thrust, self.h_min_anti = thrust[11], anti[11]
        # the liner drags the skirt along U = v_p (+ up the piston): + toward the crankcase
        # is minus that
        F_axial = pm.axial(self._pads)[0]
        self.F_fric_skirt = -F_axial
        self.P_fric_skirt = F_axial * self.v_p
