"""Multi-species evaporation of the oil film from the exposed liner (seed 000 §3.5, Eq. 18-24).

Per species i and unit area, seed 000 Eq. 22, mdot_i = g_i eps_i, with

* the mass transfer conductance of the Chilton-Colburn analogy (Eq. 19-20),
  g_i = (h / c_p) (rho c_p D_i / k)^(2/3), h from Woschni (Eq. 18) and rho, c_p, k of the
  cylinder gas (air) at the interface temperature (seed 000 writes c_p,i; the analogy
  uses the carrier gas's heat capacity, which is what is used here);
* the diffusion coefficient of Eq. 21 (Fuller's form in SI),
  D_i = 0.01 T^1.75 (1/M_i + 1/M_air)^0.5 / (p (v_i^(1/3) + v_air^(1/3))^2), M in g/mol;
* the interface mass fraction of Raoult's law (Eq. 23), eps_i = chi_i p_s,i M_i / (p M_air),
  chi_i the mole fraction of species i in the film, and the Antoine equation (Eq. 24),
  p_s,i = 133.3 10^(A_i - B_i / (C_i + T_int)) [Pa], T_int = the local liner temperature.

Species data come from the `chemicals` library (molar mass, formula, critical point and
acentric factor).  The Antoine coefficients are tabulated ones, as seed 000 takes its
from a handbook (its ref. 34): Landolt-Boernstein's fits to measured vapour pressures
(Dykyj, Svoboda, Wilhoit, Frenkel & Hall, Landolt-Boernstein IV/20, the table chemicals
ships), else Poling, Prausnitz & O'Connell (The Properties of Gases and Liquids, 5th ed.,
App. A); only a species in neither is fitted to the Lee-Kesler vapour pressure over
350-700 K.  The tables' ranges start at 400-500 K for C22-C36; a liner at 390-450 K
uses them extrapolated, where the Lee-Kesler estimate differs by up to a factor 2.5
(C36 at 400 K).  Diffusion volumes from the formula with Fuller's atomic increments
(C 15.9, H 2.31; air 19.7; Fuller, Schettler & Giddings 1966).
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import curve_fit

from . import vapor_kernel

M_AIR = 28.96  # [g/mol]
V_AIR = 19.7  # Fuller diffusion volume of air [-]
_FULLER = {"C": 15.9, "H": 2.31, "O": 6.11, "N": 4.54, "S": 22.9}


@dataclass(frozen=True)
class Species:
    """One oil pseudo-species: name, molar mass M [g/mol], Antoine A, B [K], C [K] (mmHg
    form of Eq. 24 with T in K), Fuller diffusion volume v [-]."""

    name: str
    M: float
    A: float
    B: float
    C: float
    v: float

    def p_sat(self, T):
        """Saturation pressure, seed 000 Eq. 24 [Pa] (T [K])."""
        return 133.3 * 10.0 ** (self.A - self.B / (self.C + T))


#: normal boiling points of a lubricant's pseudo-species [K]: engine-oil base stocks
#: distil from about 300 degC to beyond 600 degC (simulated distillation, ASTM D6417;
#: seed 000's n-alkanes C22-C36 boil at 642-770 K); the lower bound keeps out water,
#: gases and fuel light ends, the upper one the library's data range
TB_LUBRICANT = (500.0, 1000.0)


@functools.lru_cache(maxsize=None)
def species_from_library(name: str) -> Species:
    """Species data from `chemicals`; raises ValueError for a name it does not know.

    Cached: the library's tables do not change within a process."""
    from chemicals import identifiers, phase_change
    from chemicals.elements import simple_formula_parser

    try:
        meta = identifiers.search_chemical(name)
    except Exception as err:  # chemicals raises a bare Exception for unknown names
        raise ValueError(f"species {name!r} is not known to the chemicals library") from err
    cas = meta.CASs
    Tb = phase_change.Tb(cas)
    lo, hi = TB_LUBRICANT
    if not (Tb and lo <= Tb <= hi):
        raise ValueError(f"species {name!r} boils at {Tb or float('nan'):g} K at 1 atm: it is no "
                         f"oil pseudo-species; valid normal boiling points [{lo:g}, {hi:g}] K")
    A, B, C = _tabulated_antoine(cas) or _lee_kesler_antoine(name, cas, Tb)
    atoms = simple_formula_parser(meta.formula)
    v = sum(_FULLER[el] * n for el, n in atoms.items())
    return Species(name, float(meta.MW), float(A), float(B), float(C), float(v))


_MMHG = math.log10(133.3)  # Eq. 24's pressure unit, in log10 Pa


def _tabulated_antoine(cas):
    """(A, B, C) of Eq. 24 (log10 mmHg, T in K) from Landolt-Boernstein's table (ln Pa),
    else Poling's (log10 Pa); None if neither lists the species."""
    from chemicals import vapor_pressure

    vapor_pressure.load_vapor_pressure_dfs()
    if cas in vapor_pressure.Psat_data_Landolt_Antoine.index:
        r = vapor_pressure.Psat_data_Landolt_Antoine.loc[cas]
        return r.A / math.log(10.0) - _MMHG, r.B / math.log(10.0), r.C
    if cas in vapor_pressure.Psat_data_AntoinePoling.index:
        r = vapor_pressure.Psat_data_AntoinePoling.loc[cas]
        return r.A - _MMHG, r.B, r.C
    return None


def _lee_kesler_antoine(name, cas, Tb):
    """(A, B, C) of Eq. 24 fitted to the Lee-Kesler vapour pressure over 350-700 K."""
    from chemicals import acentric, critical, vapor_pressure

    Tc, Pc, omega = critical.Tc(cas), critical.Pc(cas), acentric.omega(cas)
    if not (Tc and Pc and omega):
        raise ValueError(f"species {name!r}: the chemicals library has no critical data")
    if not 0.5 < vapor_pressure.Lee_Kesler(Tb, Tc, Pc, omega) / 101325.0 < 2.0:
        raise ValueError(f"species {name!r}: the library's critical data and acentric factor "
                         f"(omega = {omega:g}) miss its normal boiling point {Tb:g} K by more "
                         f"than a factor 2; choose another species")
    T = np.linspace(350.0, min(700.0, 0.95 * Tc), 40)
    log_p = np.log10(np.array([vapor_pressure.Lee_Kesler(t, Tc, Pc, omega) for t in T]) / 133.3)
    (A, B, C), _ = curve_fit(lambda t, a, b, c: a - b / (c + t), T, log_p, p0=(7.0, 2500.0, -80.0),
                             maxfev=20000)
    return A, B, C


def mass_fractions(species, chi) -> np.ndarray:
    """Mass fractions of the species from their mole fractions ``chi`` [-]."""
    xM = np.asarray(chi, dtype=float) * np.array([s.M for s in species])
    return xM / xM.sum()


def air_properties(T, p):
    """Density [kg/m^3], c_p [J/(kg K)] and conductivity [W/(m K)] of air at T [K], p [Pa].

    Ideal gas; c_p (quadratic) and k (power law) fitted to the air tables of Incropera &
    DeWitt, within 3 % (c_p) and 4 % (k) over 300-1200 K.
    """
    rho = p / (287.05 * T)
    cp = 1007.0 + 0.1131 * (T - 300.0) + 1.119e-4 * (T - 300.0) ** 2
    k = 0.0263 * (T / 300.0) ** 0.8
    return rho, cp, k


def diffusion_coefficient(sp: Species, T, p):
    """Seed 000 Eq. 21 [m^2/s] (T [K], p [Pa])."""
    return (0.01 * T ** 1.75 * math.sqrt(1.0 / sp.M + 1.0 / M_AIR)
            / (p * (sp.v ** (1.0 / 3.0) + V_AIR ** (1.0 / 3.0)) ** 2))


def transfer_coefficients(species, T_int):
    """Per species, the flux per unit mole fraction and per h_gas / p_gas, seed 000 Eq. 19-24:
    mdot_i = (h_gas / p_gas) chi_i C_i(T_int).

    rho ~ p and D ~ 1/p (Eq. 21), so g_i = (h / c_p) (rho c_p D_i / k)^(2/3) is p-free
    at fixed h, and eps_i = chi_i p_s,i M_i / (p M_air) carries the 1/p.  C depends on
    the interface temperature only, so a liner's nodes compute it once.

    T_int : ndarray (...) [K]; returns ndarray (..., n_species) [kg Pa K / J].
    """
    T = np.asarray(T_int, dtype=float)
    rho_over_p, cp, k = air_properties(T, 1.0)
    out = np.empty(T.shape + (len(species),))
    for i, sp in enumerate(species):
        pD = diffusion_coefficient(sp, T, 1.0)  # p D [Pa m^2/s]
        out[..., i] = (rho_over_p * cp * pD / k) ** (2.0 / 3.0) / cp * sp.p_sat(T) * sp.M / M_AIR
    return out


def evaporation_flux(species, chi, h_gas, T_int, p_gas):
    """Evaporated mass per area and time of each species, seed 000 Eq. 19-24.

    Parameters
    ----------
    species : sequence of Species
    chi : ndarray (..., n_species)
        Mole fractions in the film [-] (rows may be all zero: dry).
    h_gas : float
        Woschni heat transfer coefficient, seed 000 Eq. 18 [W/(m^2 K)].
    T_int : ndarray (...)
        Interface (liner) temperature [K].
    p_gas : float
        Cylinder pressure [Pa].

    Returns
    -------
    ndarray (..., n_species)
        Mass flux [kg/(m^2 s)].
    """
    return h_gas / p_gas * chi * transfer_coefficients(species, T_int)


def evaporate(species, mass, h_gas, T_int, p_gas, dt, exposed):
    """Remove one step of evaporation from the exposed film; never more than is there
    (the node update of :func:`vapor_step`, :func:`.vapor_kernel.evaporate_node`).

    mass: (..., n_species) [kg/m^2]; exposed: boolean (...). Returns (new mass, removed).
    """
    new = np.array(mass, dtype=float)
    coefficients = np.broadcast_to(transfer_coefficients(species, T_int), new.shape)
    M = np.array([s.M for s in species])
    rows, coeff = new.reshape(-1, new.shape[-1]), coefficients.reshape(-1, new.shape[-1])
    out = np.zeros(new.shape[-1])
    for k in np.flatnonzero(np.broadcast_to(exposed, new.shape[:-1]).ravel()):
        vapor_kernel.evaporate_node(rows[k], coeff[k], M, h_gas / p_gas * dt, out)
    return new, np.asarray(mass) - new


@functools.lru_cache(maxsize=16)
def _node_coefficients(species: tuple, T: bytes):
    """transfer_coefficients at a liner's node temperatures, and the molar masses."""
    return (transfer_coefficients(species, np.frombuffer(T)),
            np.array([s.M for s in species]))


@dataclass(frozen=True)
class VaporLiner:
    """Liner nodes for evaporation (seed 000 Fig. 13-14).

    z [m] node centres down from the top ring's TDC position; T [K] their temperatures;
    dry: nodes above the oil control ring's TDC position (no supply from it); n_phi
    circumferential sectors of the dry region (the top ring's gap vortex moves around).
    """

    z: np.ndarray
    T: np.ndarray
    dry: np.ndarray
    n_phi: int
    circumference: float

    @property
    def dz(self) -> float:
        return float(self.z[1] - self.z[0])

    @property
    def n_dry(self) -> int:
        """Nodes of the dry region (the first ones: z grows down)."""
        return int(np.count_nonzero(self.dry))


@dataclass
class VaporState:
    """Species masses per area: below (n_z, n_s) uniform around the bore, dry
    (n_phi, n_dry, n_s) on the dry region's nodes; accounts per species [kg]: laid by
    the rings, taken back by them, evaporated below and in the dry region."""

    below: np.ndarray
    dry: np.ndarray
    laid: np.ndarray
    taken: np.ndarray
    evap_below: np.ndarray
    evap_dry: np.ndarray


def make_liner(stroke, z_ocr_tdc, T_top, T_bottom, circumference, n_z=80, n_phi=72) -> VaporLiner:
    """Nodes over the stroke, linear temperature from T_top (z = 0) to T_bottom (z = stroke)."""
    z = (np.arange(n_z) + 0.5) * stroke / n_z
    return VaporLiner(z=z, T=T_top + (T_bottom - T_top) * z / stroke, dry=z < z_ocr_tdc,
                      n_phi=n_phi, circumference=circumference)


def initial_vapor_state(liner: VaporLiner, n_species: int) -> VaporState:
    z = np.zeros(n_species)
    return VaporState(np.zeros((liner.z.size, n_species)),
                      np.zeros((liner.n_phi, liner.n_dry, n_species)), z.copy(), z.copy(),
                      z.copy(), z.copy())


def vapor_step(liner: VaporLiner, state: VaporState, species, fresh, h_below, h_dry, x_prev, x_now,
               z_ocr, phi_vortex, vortex_width, h_gas, p_gas, dt) -> VaporState:
    """One step: the rings lay fresh oil where they pass, the exposed film evaporates.

    Parameters
    ----------
    fresh : ndarray (n_s,)
        Mass per volume of each species in fresh oil [kg/m^3] (density x mass fraction).
    h_below : ndarray (n_z,)
        Film the oil control ring leaves at each node [m] (RingLinerLubrication).
    h_dry : float
        Film a flooded top ring leaves in its gap vortex [m] (seed 000 §3.5).
    x_prev, x_now : float
        Piston positions at the start and end of the step [m]; the top ring is at z = x_p.
    z_ocr : float
        Oil control ring position below the top ring [m].
    phi_vortex : float
        Centre of the vortex sector (top ring gap position) [deg]; vortex_width [deg].
    h_gas, p_gas
        Woschni coefficient [W/(m^2 K)] and cylinder pressure [Pa].
    """
    lo, hi = min(x_prev, x_now), max(x_prev, x_now)
    new = VaporState(state.below.copy(), state.dry.copy(), state.laid.copy(), state.taken.copy(),
                     state.evap_below.copy(), state.evap_dry.copy())
    phi = (np.arange(liner.n_phi) + 0.5) * 360.0 / liner.n_phi
    in_vortex = np.abs((phi - phi_vortex + 180.0) % 360.0 - 180.0) <= 0.5 * vortex_width
    coefficients, M = _node_coefficients(tuple(species), liner.T.tobytes())
    # open to the cylinder gas: the nodes above the top ring (z grows down: a prefix)
    n_open = int(np.searchsorted(liner.z, x_now))
    vapor_kernel.advance(new.below, new.dry, new.laid, new.taken, new.evap_below, new.evap_dry,
                         liner.z, liner.n_dry, n_open, np.asarray(fresh, dtype=float),
                         np.asarray(h_below, dtype=float), float(h_dry), lo, hi, float(z_ocr),
                         in_vortex, coefficients, M, h_gas / p_gas * dt,
                         liner.circumference * liner.dz)
    return new


def film_mass(liner: VaporLiner, state: VaporState) -> np.ndarray:
    """Oil on the liner per species [kg]."""
    return vapor_kernel.film_mass(state.below, state.dry, liner.circumference * liner.dz)
