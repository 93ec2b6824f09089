"""Inter-ring gas network: vessels joined by orifices, a labyrinth seal.

Seed 001 §2.1 and Fig. 2 (AVL GLIDE), seed 004 §2.2 and Fig. 2, seed 003 §3.4.

Vessels (index): 0 crown land (above ring 1), 1 groove 1 (behind ring 1), 2 second
land, 3 groove 2, 4 third land, 5 groove 3 (behind the oil control ring); boundaries
6 cylinder and 7 crankcase.  Orifices (index: from -> to, positive toward the
crankcase):

    0 top land clearance   cylinder -> crown       pi B c_land1
    1, 4, 7 upper flanks   land above -> groove i  pi D_i g_upper + residual
    2, 5, 8 lower flanks   groove i -> land below  pi D_i g_lower + residual
    3, 6, 9 ring gaps      land above -> land below  s_hot * gap depth
    10 oil-ring drain      groove 3 -> crankcase   drain holes

Flow: seed 001 Eq. 1 (:mod:`ringfmu.physics.orifice`).  Vessel state: isothermal at the
local piston temperature, p = m R T / V (seed 001 Eq. 2, in its time-continuous form),
or, as an option, an energy balance per vessel with wall heat transfer (seed 004 §2.2).
Residual flow area of a flank (seed 001 Eq. 3): ``A = A0 exp(-p_F f_eps / 50 bar)``
with A0 = pi D h_res and p_F the contact pressure of the ring on that flank, taken as
the net axial gas pressure pressing it there (the paper gives the form, not h_res or
f_eps: h_res = 0.25 um (about the flank roughness), f_eps = 1 are chosen: a gap that closes by 1/e
at 50 bar).  Flank gaps from lift and twist: the face rotates about the cross-section
centroid, so the gap at the inner and outer edge differs by twist * radial width and
the narrower edge controls the flow.  Ring gaps widen or close with the thermal
expansion of bore and ring: s_hot = s + pi B (a_bore (T_liner - T_ref) - a_ring (T_ring - T_ref)),
the ring at the mean of its groove's piston temperature and the liner temperature
(it conducts the piston's heat to the liner).

Integration: the network is stiff (volumes of 1e-7 m^3, pressure ratios near 200).
Each communication step is integrated by the adaptive L-stable SDIRK2 of
:mod:`ringfmu.physics.stiff` (compiled with the isothermal vessels' balance:
:mod:`ringfmu.physics.stiff_kernel`); the cumulated flows from the cylinder and into the
crankcase are integrated by the same stages, so the gas mass balance closes to
rounding error.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import gas_kernel, stiff
from .orifice import R_GAS

N_VESSELS = 6
CYL, CC = 6, 7
VESSELS = ("crown", "groove1", "land2", "groove2", "land3", "groove3")
#: (from, to) of every orifice, see the module docstring
ORIFICES = ((CYL, 0), (0, 1), (1, 2), (0, 2), (2, 3), (3, 4), (2, 4), (4, 5), (5, CC), (4, CC),
            (5, CC))
_FROM = np.array([a for a, _ in ORIFICES])
_TO = np.array([b for _, b in ORIFICES])
_UPPER, _LOWER, _GAP = np.array([1, 4, 7]), np.array([2, 5, 8]), np.array([3, 6, 9])
#: vessel above, groove behind, vessel below each ring (7 = crankcase)
RING_SIDES = ((0, 1, 2), (2, 3, 4), (4, 5, CC))
_ABOVE = np.array([a for a, _, _ in RING_SIDES])
_BELOW = np.array([c for _, _, c in RING_SIDES])
P_RESIDUAL_REF = 50e5  # the "50" of seed 001 Eq. 3, read as bar
MAX_SUBSTEPS = 20000  # of the integrator in one step (as stiff.integrate)


@dataclass(frozen=True)
class Ring:
    """One ring in its groove.

    Parameters
    ----------
    height : float
        Axial height of the ring [m].
    width : float
        Radial width of the ring [m].
    clearance : float
        Axial clearance in the groove, groove width minus ring height [m].
    groove_depth : float
        Radial depth of the groove below the land's outer diameter [m].
    end_gap : float
        Cold end gap in the bore, at T_ref [m].
    gap_depth : float
        Radial extent of the flow passage through the end gap [m].
    cd_gap, cd_flank : float
        Discharge coefficients of the end gap and of the flank clearances [-].
    """

    height: float
    width: float
    clearance: float
    groove_depth: float
    end_gap: float
    gap_depth: float
    cd_gap: float = 0.65
    cd_flank: float = 0.7


@dataclass(frozen=True)
class PackGeometry:
    """Piston ring pack geometry for the gas network.

    Parameters
    ----------
    bore : float
        Cylinder bore [m].
    land_height : tuple of 3 float
        Axial height of the top, second and third land [m].
    land_clearance : tuple of 3 float
        Radial piston-to-liner clearance of each land [m].
    chamfer : tuple of 3 float
        45-degree chamfer size at the groove edges below each land [m].
    rings : tuple of 3 Ring
        Top, second and oil control ring.
    drain_area : float
        Flow area of the oil control ring groove's drain holes [m^2].
    cd_topland, cd_drain : float
        Discharge coefficients of the top land clearance and the drain [-].
    residual_gap : float
        h_res of seed 001 Eq. 3: equivalent flank gap at zero contact pressure [m].
    f_eps : float
        Surface elasticity factor of seed 001 Eq. 3 [-].
    alpha_ring, alpha_bore : float
        Thermal expansion coefficients of ring and liner [1/K].
    T_liner : float
        Liner temperature at the rings, for the hot end gap [K].
    T_ref : float
        Temperature at which the end gaps are given [K].
    kappa : float
        Ratio of specific heats of the crevice gas [-].
    heat_transfer_factor : float
        Multiplier on the wall heat transfer of the energy option [-].
    """

    bore: float
    land_height: tuple
    land_clearance: tuple
    chamfer: tuple
    rings: tuple
    drain_area: float = 2.5e-5
    cd_topland: float = 0.7
    cd_drain: float = 0.6
    residual_gap: float = 0.25e-6
    f_eps: float = 1.0
    alpha_ring: float = 11.5e-6
    alpha_bore: float = 11.0e-6
    T_liner: float = 420.0
    T_ref: float = 293.15
    kappa: float = 1.35
    heat_transfer_factor: float = 1.0


def ring_diameter(geom: PackGeometry, i: int) -> float:
    """Mean diameter of ring i's flanks [m]."""
    return geom.bore - geom.rings[i].width


def vessel_volumes(geom: PackGeometry, lift=(0.0, 0.0, 0.0)) -> np.ndarray:
    """Gas volume of each vessel [m^3] with the rings at the given lifts [m].

    Lands: annulus of the land clearance over the land height, the chamfers of the
    groove edges bounding it, and the flank clearances open to it: the gap above each
    ring below the land (clearance - lift) and the gap under the ring above it (lift).
    Grooves: the space behind the ring (groove depth plus land clearance minus ring
    width) over the groove width.  A lift moves volume between the lands around a
    ring; with masses as the states, p = m R T / V(lift) follows it.
    """
    B = geom.bore
    V = np.empty(N_VESSELS)
    for j in range(3):
        ring = geom.rings[j]
        V[2 * j] = np.pi * B * (geom.land_clearance[j] * geom.land_height[j] + geom.chamfer[j] ** 2)
        back = ring.groove_depth + geom.land_clearance[j] - ring.width
        root = B - 2.0 * (geom.land_clearance[j] + ring.groove_depth)
        V[2 * j + 1] = np.pi * (root + back) * back * (ring.height + ring.clearance)
    for j, ring in enumerate(geom.rings):
        flank = np.pi * ring_diameter(geom, j) * ring.width
        V[2 * j] += flank * (ring.clearance - lift[j])
        if j < 2:
            V[2 * j + 2] += flank * lift[j]
    return V


def check_pack(geom: PackGeometry) -> list[str]:
    """Non-physical geometry, each problem naming the parameter, value and valid range."""
    problems = []
    for j, ring in enumerate(geom.rings, start=1):
        back = ring.groove_depth + geom.land_clearance[j - 1] - ring.width
        if back <= 0.0:
            problems.append(
                f"groove_depth{j} = {ring.groove_depth:g} m leaves no volume behind ring {j}: "
                f"valid range groove_depth{j} > width{j} - c_land{j} = "
                f"{ring.width - geom.land_clearance[j - 1]:g} m")
        if 2.0 * (geom.land_clearance[j - 1] + ring.groove_depth) >= geom.bore:
            problems.append(f"groove_depth{j} = {ring.groove_depth:g} m is deeper than the piston "
                            f"radius; valid range < {geom.bore / 2 - geom.land_clearance[j - 1]:g} m")
    V = vessel_volumes(geom)
    for name, v in zip(VESSELS, V):
        if not v > 0.0:
            problems.append(f"volume of {name} = {v:g} m3; valid range > 0 m3")
    return problems


def flank_gaps(geom: PackGeometry, lift, twist):
    """Narrowest upper and lower flank gap of each ring [m].

    Parameters
    ----------
    geom : PackGeometry
        Ring pack.
    lift : array of 3
        Axial lift of each ring from the lower flank [m].
    twist : array of 3
        Twist angle of each ring, positive when the inner edge turns up [rad].

    Returns
    -------
    upper, lower : ndarray of 3
        Narrowest gap on each flank [m]; negative means lift and twist overlap the groove.
    """
    c = np.array([r.clearance for r in geom.rings])
    half = 0.5 * np.array([r.width for r in geom.rings]) * np.abs(np.asarray(twist))
    lift = np.asarray(lift, dtype=float)
    return c - lift - half, lift - half


def hot_end_gap(geom: PackGeometry, T_land) -> np.ndarray:
    """End gap of each ring in the hot bore [m] (<= 0 means the ends butt).

    Parameters
    ----------
    geom : PackGeometry
        Ring pack (cold gaps at T_ref, liner temperature, expansion coefficients).
    T_land : array of 3
        Piston temperature at each groove [K]; the ring is taken at the mean of it and
        the liner temperature.
    """
    cold = np.array([r.end_gap for r in geom.rings])
    T_ring = 0.5 * (np.asarray(T_land, dtype=float) + geom.T_liner)
    return cold + np.pi * geom.bore * (geom.alpha_bore * (geom.T_liner - geom.T_ref)
                                       - geom.alpha_ring * (T_ring - geom.T_ref))


@dataclass
class Boundary:
    """What drives the network over one step; pressures may vary linearly in time."""

    p_cyl0: float
    p_cyl1: float
    T_cyl: float
    p_cc: float
    T_land: np.ndarray  # 3 piston temperatures [K]: crown land/groove 1, land/groove 2, land/groove 3
    lift: np.ndarray
    twist: np.ndarray

    def p_cyl(self, s: float) -> float:
        """Cylinder pressure at the fraction s in [0, 1] of the step [Pa]."""
        return self.p_cyl0 + (self.p_cyl1 - self.p_cyl0) * s


@dataclass
class NetworkState:
    """Masses (and internal energies) in the vessels and the cumulated boundary flows."""

    m: np.ndarray  # [kg] per vessel
    m_from_cyl: float = 0.0  # net mass that entered from the cylinder [kg]
    m_to_cc: float = 0.0  # mass that left into the crankcase (blow-by) [kg]
    h_sub: float = field(default=0.0)  # last accepted substep [s]
    U: np.ndarray | None = None  # internal energy per vessel [J], energy option only
    e_from_cyl: float = 0.0  # net enthalpy from the cylinder [J], energy option only
    e_to_cc: float = 0.0  # enthalpy into the crankcase [J], energy option only
    q_wall: float = 0.0  # heat given to the walls [J], energy option only


def wall_heat_conductance(geom: PackGeometry, T) -> np.ndarray:
    """h A of each vessel's walls [W/K] for the energy option (seed 004 §2.2).

    Laminar flow between parallel plates at constant wall temperature, Nu = 7.54 on the
    hydraulic diameter 2 * (channel width) (Shah & London 1978); gas conductivity of air,
    k = 0.0241 (T / 273.15)^0.81 W/(m K) (power-law fit of tabulated data, 250-1000 K).
    Walls: piston and liner along each land; groove root and ring back in each groove.
    """
    k_gas = 0.0241 * (np.asarray(T) / 273.15) ** 0.81
    hA = np.empty(N_VESSELS)
    B = geom.bore
    for j, ring in enumerate(geom.rings):
        c = geom.land_clearance[j]
        hA[2 * j] = 7.54 * k_gas[2 * j] / (2.0 * c) * 2.0 * np.pi * B * geom.land_height[j]
        back = ring.groove_depth + c - ring.width
        root = B - 2.0 * (c + ring.groove_depth)
        hA[2 * j + 1] = (7.54 * k_gas[2 * j + 1] / (2.0 * back)
                         * 2.0 * np.pi * root * (ring.height + ring.clearance))
    return hA * geom.heat_transfer_factor


class GasNetwork:
    """Right-hand side and stepping of the ring-pack gas network.

    Parameters
    ----------
    geom : PackGeometry
        Ring pack.
    energy : bool
        False (default): isothermal vessels at the piston temperatures (seed 001 Eq. 2).
        True: each vessel's temperature follows its energy balance with enthalpy
        fluxes of the orifice flows and wall heat transfer to the piston temperature
        (seed 004 §2.2).
    """

    RTOL = 1e-6
    ATOL_PA = 1000.0  # [Pa]: 10 mbar; land pressures matter from 0.1 bar up

    def __init__(self, geom: PackGeometry, energy: bool = False):
        self.geom = geom
        self.energy = energy
        self.cv = R_GAS / (geom.kappa - 1.0)
        self.cp = geom.kappa * self.cv
        self.V = vessel_volumes(geom)  # rings seated on their lower flanks
        self.D = np.array([ring_diameter(geom, i) for i in range(3)])
        self.cd_flank = np.array([r.cd_flank for r in geom.rings])
        self.cd_gap = np.array([r.cd_gap for r in geom.rings])
        self.gap_depth = np.array([r.gap_depth for r in geom.rings])
        self._inc = np.zeros((N_VESSELS, len(ORIFICES)))  # d m_k / dt = inc @ mdot
        for j, (a, b) in enumerate(ORIFICES):
            if a < N_VESSELS:
                self._inc[a, j] -= 1.0
            if b < N_VESSELS:
                self._inc[b, j] += 1.0
        self._into_cc = np.array([b == CC for _, b in ORIFICES], dtype=float)
        self._residual0 = self.cd_flank * np.pi * self.D * geom.residual_gap

    # -- algebraic parts --------------------------------------------------------------
    def temperatures(self, T_land) -> np.ndarray:
        """Vessel temperatures: each land and the groove below it at its piston temperature."""
        return np.repeat(np.asarray(T_land, dtype=float), 2)

    def volumes(self, lift) -> np.ndarray:
        """Vessel volumes at the given ring lifts [m^3]."""
        return vessel_volumes(self.geom, lift)

    def pressures(self, m, T_land, lift=(0.0, 0.0, 0.0)) -> np.ndarray:
        """Vessel pressures of isothermal vessels from masses, p = m R T / V [Pa]."""
        return m * R_GAS * self.temperatures(T_land) / self.volumes(lift)

    def initial_state(self, p, T_land, lift=(0.0, 0.0, 0.0)) -> NetworkState:
        """Every vessel at pressure p [Pa] and its piston temperature, rings at ``lift``."""
        T = self.temperatures(T_land)
        m = p * self.volumes(lift) / (R_GAS * T)
        return NetworkState(m, U=m * self.cv * T if self.energy else None)

    def state_temperatures(self, state: NetworkState, T_land) -> np.ndarray:
        """Vessel gas temperatures [K]."""
        if state.U is None:
            return self.temperatures(T_land)
        return state.U / (state.m * self.cv)

    def state_pressures(self, state: NetworkState, T_land, lift=(0.0, 0.0, 0.0)) -> np.ndarray:
        """Vessel pressures [Pa]."""
        return state.m * R_GAS * self.state_temperatures(state, T_land) / self.volumes(lift)

    def state_flows(self, state: NetworkState, bc: Boundary) -> np.ndarray:
        """Orifice flows at the end of a step [kg/s]."""
        return self.flows(state.m, bc, 1.0, T=self.state_temperatures(state, bc.T_land))

    def fixed_areas(self, bc: Boundary) -> np.ndarray:
        """Cd * A of every orifice without the flanks' residual areas [m^2]; constant in a step."""
        g = self.geom
        upper, lower = flank_gaps(g, bc.lift, bc.twist)
        area = np.empty(len(ORIFICES))
        area[0] = g.cd_topland * np.pi * g.bore * g.land_clearance[0]
        area[_UPPER] = self.cd_flank * np.pi * self.D * np.maximum(upper, 0.0)
        area[_LOWER] = self.cd_flank * np.pi * self.D * np.maximum(lower, 0.0)
        area[_GAP] = self.cd_gap * np.maximum(hot_end_gap(g, bc.T_land), 0.0) * self.gap_depth
        area[10] = g.cd_drain * g.drain_area
        return area

    def flows(self, m, bc: Boundary, s: float = 1.0, fixed=None, T=None, T_all_out=None, V=None):
        """Mass flow through every orifice, positive toward the crankcase [kg/s]
        (:func:`ringfmu.physics.gas_kernel.flows`): the ``fixed`` Cd A (default: at the
        lifts of ``bc``) plus the flanks' residual areas (seed 001 Eq. 3).

        ``T`` are the vessel temperatures (default: isothermal at the piston), ``V`` the
        volumes (default: at the lifts of ``bc``); ``T_all_out`` receives the vessel,
        cylinder and crankcase temperatures.
        """
        if T is None:
            T = self.temperatures(bc.T_land)
        if V is None:
            V = self.volumes(bc.lift)
        if T_all_out is not None:
            T_all_out[:N_VESSELS] = T
            T_all_out[CYL], T_all_out[CC] = bc.T_cyl, T[-1]
        g = self.geom
        return gas_kernel.flows(np.asarray(m, dtype=float), np.asarray(T, dtype=float),
                                np.asarray(V, dtype=float), float(bc.p_cyl(s)), float(bc.p_cc),
                                float(bc.T_cyl), self.fixed_areas(bc) if fixed is None else fixed,
                                self._residual0, g.f_eps / P_RESIDUAL_REF, float(g.kappa),
                                _FROM, _TO, _ABOVE, _BELOW, _UPPER, _LOWER)

    def rhs(self, m, bc: Boundary, s: float, fixed=None, V=None):
        """d m / dt of isothermal vessels, and the flows [kg/s]."""
        # Newton trial states may leave the physical range; the integrator rejects them
        mdot = self.flows(np.maximum(m, 1e-30), bc, s, fixed, V=V)
        return self._inc @ mdot, mdot

    def rhs_energy(self, y, bc: Boundary, s: float, fixed, T_wall, V):
        """d(m, U)/dt with the energy balance; quadratures: mass and enthalpy in and out, wall heat."""
        # Newton trial states may leave the physical range; the integrator rejects them
        m, U = np.maximum(y[:N_VESSELS], 1e-30), np.maximum(y[N_VESSELS:], 1e-30)
        T = U / (m * self.cv)
        T_all = np.empty(N_VESSELS + 2)
        mdot = self.flows(m, bc, s, fixed, T=T, T_all_out=T_all, V=V)
        H = mdot * self.cp * np.where(mdot >= 0.0, T_all[_FROM], T_all[_TO])
        q_wall = wall_heat_conductance(self.geom, T) * (T - T_wall)
        dy = np.concatenate([self._inc @ mdot, self._inc @ H - q_wall])
        quad = np.array([mdot[0], mdot @ self._into_cc, H[0], H @ self._into_cc, q_wall.sum()])
        return dy, quad

    # -- time stepping ------------------------------------------------------------
    def step(self, state: NetworkState, H: float, bc: Boundary) -> NetworkState:
        """Advance by one communication step H [s] (adaptive SDIRK2, :mod:`.stiff`)."""
        fixed = self.fixed_areas(bc)
        V = self.volumes(bc.lift)
        if state.U is not None:
            return self._step_energy(state, H, bc, fixed, V)

        T = self.temperatures(bc.T_land)
        g = self.geom
        args = (T, np.asarray(V, dtype=float), float(bc.p_cyl0), float(bc.p_cyl1), float(bc.p_cc),
                float(bc.T_cyl), fixed, self._residual0, g.f_eps / P_RESIDUAL_REF, float(g.kappa),
                _FROM, _TO, _ABOVE, _BELOW, _UPPER, _LOWER, self._inc, self._into_cc)
        # absolute tolerance: the mass of each vessel at ATOL_PA
        atol = self.ATOL_PA * V / (R_GAS * T)
        status, m, q, h = gas_kernel.integrate_masses(np.asarray(state.m, dtype=float), float(H),
                                                      float(state.h_sub), atol, self.RTOL,
                                                      MAX_SUBSTEPS, args)
        if status != 0:
            raise RuntimeError(f"stiff integrator: more than {MAX_SUBSTEPS} substeps in one step")
        return NetworkState(m, state.m_from_cyl + q[0], state.m_to_cc + q[1], h)

    def _step_energy(self, state, H, bc, fixed, V):
        T_wall = self.temperatures(bc.T_land)
        atol_m = self.ATOL_PA * V / (R_GAS * T_wall)
        atol = np.concatenate([atol_m, atol_m * self.cv * T_wall])
        y, q, h = stiff.integrate(lambda y, s: self.rhs_energy(y, bc, s, fixed, T_wall, V),
                                  np.concatenate([state.m, state.U]), H, state.h_sub, atol, self.RTOL)
        return NetworkState(y[:N_VESSELS], state.m_from_cyl + q[0], state.m_to_cc + q[1], h,
                            y[N_VESSELS:], state.e_from_cyl + q[2], state.e_to_cc + q[3],
                            state.q_wall + q[4])
