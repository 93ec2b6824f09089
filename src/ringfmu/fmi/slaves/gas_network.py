"""GasNetwork unit: inter-ring vessels and orifices (physics: :mod:`ringfmu.physics.gas_network`).

Default ring pack: a 95.4 mm truck diesel (the Isuzu 4JJ1 of seed 003, whose paper
gives no ring data).  Axial clearances from seed 004 (0.20 mm top, 0.30 mm second and
oil ring); ring heights and widths typical of this bore (seed 002 Table 1 scaled);
cold end gaps 0.45 / 0.70 / 0.50 mm (about 0.26 / 0.61 / 0.46 mm hot at full-load
temperatures) and gap passages as deep as the land clearances, which gives gap areas
of 0.1-0.2 mm^2, the order used for heavy-duty diesels in the MIT ring-pack models
behind seed 000.
"""
from __future__ import annotations

import math

import numpy as np

from ...physics import gas_network as gn
from ..interface import FmiError, input_, output, parameter
from ..slave import RingSlave
from .crank_kinematics import BORE

_RPM2000 = 2000.0 * math.pi / 30.0
# per ring: height, radial width, axial clearance, groove depth, end gap, gap depth [m]
_RINGS = ((2.5e-3, 3.4e-3, 0.20e-3, 4.0e-3, 0.45e-3, 0.35e-3),
          (2.0e-3, 3.4e-3, 0.30e-3, 4.0e-3, 0.70e-3, 0.20e-3),
          (3.0e-3, 2.4e-3, 0.30e-3, 3.0e-3, 0.50e-3, 0.25e-3))
# per land: height, clearance, chamfer [m]
_LANDS = ((12.0e-3, 0.35e-3, 0.3e-3), (6.0e-3, 0.30e-3, 0.3e-3), (5.0e-3, 0.25e-3, 0.3e-3))
_LAND_T = (520.0, 460.0, 430.0)  # piston temperatures at full load [K]


def _ring_params():
    out = []
    for i, (h, w, c, d, s, g) in enumerate(_RINGS, start=1):
        out += [
            parameter(f"height{i}", h, "m", f"Axial height of ring {i}", display_unit="mm",
                      min=1e-4, max=0.02),
            parameter(f"width{i}", w, "m", f"Radial width of ring {i}", display_unit="mm",
                      min=1e-4, max=0.05),
            parameter(f"clearance{i}", c, "m", f"Axial clearance of ring {i} in its groove",
                      display_unit="mm", min=1e-6, max=2e-3),
            parameter(f"groove_depth{i}", d, "m", f"Radial depth of groove {i} below the land",
                      display_unit="mm", min=1e-4, max=0.05),
            parameter(f"end_gap{i}", s, "m", f"End gap of ring {i} in the bore at T_ref",
                      display_unit="mm", min=0.0, max=0.01),
            parameter(f"gap_depth{i}", g, "m", f"Radial extent of the flow passage of gap {i}",
                      display_unit="mm", min=0.0, max=0.01),
            parameter(f"cd_gap{i}", 0.65, None, f"Discharge coefficient of gap {i}", min=0.01, max=1.0),
            parameter(f"cd_flank{i}", 0.7, None, f"Discharge coefficient of flanks {i}",
                      min=0.01, max=1.0),
        ]
    return tuple(out)


def _land_params():
    out = []
    for i, (h, c, ch) in enumerate(_LANDS, start=1):
        out += [
            parameter(f"h_land{i}", h, "m", f"Axial height of land {i} (1 = top land)",
                      display_unit="mm", min=1e-4, max=0.1),
            parameter(f"c_land{i}", c, "m", f"Radial piston-to-liner clearance of land {i}",
                      display_unit="mm", min=1e-6, max=5e-3),
            parameter(f"chamfer{i}", ch, "m", f"45-degree chamfer at the groove edges of land {i}",
                      display_unit="mm", min=0.0, max=3e-3),
        ]
    return tuple(out)


_FLOW_INPUTS = ("p_cyl", "T_cyl", "p_cc", "lift1", "lift2", "lift3", "twist1", "twist2",
                "twist3", "T_land1", "T_land2", "T_land3")


def _outputs():
    out = [output(f"p_{name}", "Pa", f"Pressure of the {name} vessel", display_unit="bar",
                  depends=(f"T_land{1 + j // 2}",)) for j, name in enumerate(gn.VESSELS)]
    out += [output(f"T_gas_{name}", "K", f"Gas temperature of the {name} vessel",
                   depends=(f"T_land{1 + j // 2}",)) for j, name in enumerate(gn.VESSELS)]
    flow = dict(depends=_FLOW_INPUTS, display_unit="g/h")
    out.append(output("mdot_topland", "kg/s", "Flow cylinder -> crown land", **flow))
    for i in (1, 2, 3):
        out += [output(f"mdot_gap{i}", "kg/s", f"Flow through ring gap {i}, + toward crankcase", **flow),
                output(f"mdot_upper{i}", "kg/s", f"Flow over the upper flank of ring {i} into its groove",
                       **flow),
                output(f"mdot_lower{i}", "kg/s", f"Flow from groove {i} under the lower flank", **flow)]
    out += [
        output("mdot_drain", "kg/s", "Flow groove 3 -> crankcase through the drain holes", **flow),
        output("blowby", "kg/s", "Blow-by mass flow into the crankcase", **flow),
        output("blowby_std", "m3/s", "Blow-by at standard conditions (0 degC, 1.01325 bar)",
               depends=_FLOW_INPUTS, display_unit="L/min"),
        output("m_blowby", "kg", "Cumulated blow-by mass since t = 0", display_unit="g"),
        output("m_from_cylinder", "kg", "Cumulated net mass from the cylinder since t = 0",
               display_unit="g"),
        output("m_network", "kg", "Gas mass in all vessels", display_unit="g"),
        output("reverse_gap1", None, "True while gas flows up through the top ring gap",
               depends=_FLOW_INPUTS, type_=bool),
    ]
    for i, (a, b, c) in enumerate(gn.RING_SIDES, start=1):
        for tag, v, what in (("above", a, "above"), ("below", c, "below"), ("behind", b, "behind")):
            deps = ("p_cc",) if v == gn.CC else (f"T_land{1 + v // 2}",)
            out.append(output(f"p_{tag}{i}", "Pa", f"Gas pressure {what} ring {i}",
                              display_unit="bar", depends=deps))
    return tuple(out)


RHO_STD = 1.01325e5 / (gn.R_GAS * 273.15)  # DIN 1343 standard density of air [kg/m^3]


class GasNetwork(RingSlave):
    """Land and groove pressures, gap and flank flows, blow-by."""

    description = ("Inter-ring gas network (labyrinth seal): vessels and compressible orifices "
                   "(seed 001 Eq. 1-3, seed 003 Eq. 16-17, seed 004 Fig. 2), stiff implicit integration")
    default_experiment_times = (0.0, 0.12, 1.0 / 24000.0)
    interface = (
        BORE,
        *_land_params(), *_ring_params(),
        parameter("drain_area", 2.5e-5, "m2", "Flow area of the oil-ring drain holes",
                  display_unit="mm2", min=0.0, max=0.01),
        parameter("cd_topland", 0.7, None, "Discharge coefficient of the top land clearance",
                  min=0.01, max=1.0),
        parameter("cd_drain", 0.6, None, "Discharge coefficient of the drain holes", min=0.01, max=1.0),
        parameter("residual_gap", 0.25e-6, "m", "Flank gap at zero contact pressure (seed 001 Eq. 3)",
                  display_unit="um", min=0.0, max=1e-4),
        parameter("f_eps", 1.0, None, "Surface elasticity factor of seed 001 Eq. 3", min=0.0, max=100.0),
        parameter("alpha_ring", 11.5e-6, "1/K", "Thermal expansion of the rings", min=0.0, max=1e-4),
        parameter("alpha_bore", 11.0e-6, "1/K", "Thermal expansion of the liner", min=0.0, max=1e-4),
        parameter("T_liner", 420.0, "K", "Liner temperature at the rings", display_unit="degC",
                  min=200.0, max=1000.0),
        parameter("T_ref", 293.15, "K", "Temperature of the given end gaps", display_unit="degC",
                  min=200.0, max=400.0),
        parameter("kappa", 1.35, None, "Ratio of specific heats of the crevice gas", min=1.05, max=1.7),
        parameter("energy_equation", False, None,
                  "Vessel temperatures from an energy balance with wall heat transfer (seed 004) "
                  "instead of isothermal at the piston temperature (seed 001)"),
        parameter("heat_transfer_factor", 1.0, None, "Multiplier on the wall heat transfer "
                  "(energy equation only)", min=1e-3, max=1e6),
        input_("p_cyl", 1.0e5, "Pa", "Cylinder pressure", display_unit="bar", min=1.0, max=1e9),
        input_("T_cyl", 800.0, "K", "Cylinder gas temperature", min=100.0, max=5000.0),
        input_("p_cc", 1.0e5, "Pa", "Crankcase pressure", display_unit="bar", min=1.0, max=1e8),
        input_("omega", _RPM2000, "rad/s", "Engine speed (for the reversed-pressure check)",
               display_unit="rpm", min=1.0, max=2000.0),
        *(input_(f"lift{i}", 0.0, "m", f"Axial lift of ring {i} from its lower flank",
                 display_unit="um", min=0.0, max=2e-3) for i in (1, 2, 3)),
        *(input_(f"twist{i}", 0.0, "rad", f"Twist of ring {i}, + inner edge up",
                 display_unit="deg", min=-0.1, max=0.1) for i in (1, 2, 3)),
        *(input_(f"T_land{i}", t, "K", f"Piston temperature at land {i} and groove {i}",
                 display_unit="degC", min=250.0, max=1000.0) for i, t in zip((1, 2, 3), _LAND_T)),
        *_outputs(),
    )
    shared_state = ("net", "geom")

    def _geometry(self):
        rings = tuple(gn.Ring(*(getattr(self, f"{n}{i}") for n in (
            "height", "width", "clearance", "groove_depth", "end_gap", "gap_depth", "cd_gap",
            "cd_flank"))) for i in (1, 2, 3))
        trio = lambda n: tuple(getattr(self, f"{n}{i}") for i in (1, 2, 3))
        return gn.PackGeometry(
            bore=self.bore, land_height=trio("h_land"), land_clearance=trio("c_land"),
            chamfer=trio("chamfer"), rings=rings, drain_area=self.drain_area,
            cd_topland=self.cd_topland, cd_drain=self.cd_drain, residual_gap=self.residual_gap,
            f_eps=self.f_eps, alpha_ring=self.alpha_ring, alpha_bore=self.alpha_bore,
            T_liner=self.T_liner, T_ref=self.T_ref, kappa=self.kappa,
            heat_transfer_factor=self.heat_transfer_factor)

    def check_parameters(self):
        return gn.check_pack(self._geometry())

    def _check_ring_positions(self):
        upper, lower = gn.flank_gaps(self.geom, self._lifts(), self._twists())
        tol = 1e-9 * np.array([r.clearance for r in self.geom.rings])
        for i in range(3):
            if upper[i] < -tol[i] or lower[i] < -tol[i]:
                n = i + 1
                raise FmiError(
                    f"lift{n} = {getattr(self, f'lift{n}'):g} m with twist{n} = "
                    f"{getattr(self, f'twist{n}'):g} rad puts ring {n} into its groove flanks; valid "
                    f"range 0.5*width{n}*|twist{n}| <= lift{n} <= clearance{n} - 0.5*width{n}*|twist{n}|"
                    f" (clearance{n} = {self.geom.rings[i].clearance:g} m)")

    def setup(self):
        self.geom = self._geometry()
        self.net = gn.GasNetwork(self.geom, energy=self.energy_equation)
        self.state = self.net.initial_state(self.p_cc, self._t_land(), self._lifts())
        self._p_cyl_prev = self.p_cyl
        self._t_reversed = 0.0

    def _t_land(self):
        return np.array([self.T_land1, self.T_land2, self.T_land3])

    def _boundary(self, p_cyl0):
        return gn.Boundary(p_cyl0=p_cyl0, p_cyl1=self.p_cyl, T_cyl=self.T_cyl, p_cc=self.p_cc,
                           T_land=self._t_land(),
                           lift=self._lifts(), twist=self._twists())

    def _lifts(self):
        return np.array([self.lift1, self.lift2, self.lift3])

    def _twists(self):
        return np.array([self.twist1, self.twist2, self.twist3])

    def step(self, t, h):
        self._check_ring_positions()
        s_hot = gn.hot_end_gap(self.geom, self._t_land())
        if np.any(s_hot <= 0.0):
            i = int(np.argmax(s_hot <= 0.0)) + 1
            raise FmiError(f"T_land{i} = {getattr(self, f'T_land{i}'):g} K with T_liner = "
                           f"{self.T_liner:g} K closes ring gap {i} (ends butt, hot gap "
                           f"{s_hot[i - 1]:g} m); valid: T_land{i}, T_liner and end_gap{i} that "
                           f"leave a positive hot gap")
        reversed_ = self._t_reversed + h if self.p_cc > self.p_cyl else 0.0
        if reversed_ > 4.0 * math.pi / self.omega:
            raise FmiError(f"p_cc = {self.p_cc:g} Pa has stayed above p_cyl for a whole engine "
                           f"cycle ({reversed_:g} s); valid range: p_cc below the cylinder "
                           f"pressure for part of every cycle")
        self.state = self.net.step(self.state, h, self._boundary(self._p_cyl_prev))
        self._t_reversed = reversed_
        self._p_cyl_prev = self.p_cyl

    def compute_outputs(self):
        bc = self._boundary(self.p_cyl)
        p = self.net.state_pressures(self.state, bc.T_land, bc.lift)
        T = self.net.state_temperatures(self.state, bc.T_land)
        for name, pv, Tv in zip(gn.VESSELS, p, T):
            setattr(self, f"p_{name}", float(pv))
            setattr(self, f"T_gas_{name}", float(Tv))
        f = self.net.state_flows(self.state, bc)
        self.mdot_topland = float(f[0])
        for i in range(3):
            setattr(self, f"mdot_upper{i + 1}", float(f[1 + 3 * i]))
            setattr(self, f"mdot_lower{i + 1}", float(f[2 + 3 * i]))
            setattr(self, f"mdot_gap{i + 1}", float(f[3 + 3 * i]))
        self.mdot_drain = float(f[10])
        self.blowby = float(f[8] + f[9] + f[10])
        self.blowby_std = self.blowby / RHO_STD
        self.m_blowby = self.state.m_to_cc
        self.m_from_cylinder = self.state.m_from_cyl
        self.m_network = float(self.state.m.sum())
        self.reverse_gap1 = bool(f[3] < 0.0)
        p_all = np.append(p, (self.p_cyl, self.p_cc))
        for i, (a, b, c) in enumerate(gn.RING_SIDES, start=1):
            setattr(self, f"p_above{i}", float(p_all[a]))
            setattr(self, f"p_below{i}", float(p_all[c]))
            setattr(self, f"p_behind{i}", float(p_all[b]))
