"""Ring-liner contact: radial equilibrium of the face load, friction (mixed lubrication).

The face load per unit circumference (from RingDynamics: tension plus net gas load)
is carried by the oil film (:mod:`ringfmu.physics.ring_film`) and by asperity contact
(Greenwood-Tripp, :mod:`ringfmu.physics.roughness`, seed 002 Eq. 2-3, seed 003 Eq. 14);
the minimum film thickness is the one at which they balance (quasi-static radial
equilibrium).  Friction (seed 003 Eq. 8-11, seed 004 Eq. 8): viscous shear of the film
plus asperity friction zeta * W_a with zeta = 0.17 (seed 003 §3.3); power |F U| (seed
004 Eq. 9).
"""
from __future__ import annotations

from dataclasses import dataclass

from . import contact_kernel, film_kernel, ring_film, roughness


@dataclass(frozen=True)
class Surfaces:
    """Rough ring and liner surfaces (defaults: seed 004 Table 4).

    Parameters
    ----------
    sigma : float
        Composite rms roughness [m].
    eta : float
        Asperity summit density [1/m^2].
    beta : float
        Asperity summit radius [m].
    E_c : float
        Composite elastic modulus E' [Pa].
    zeta : float
        Asperity friction (shear strength) coefficient [-].
    """

    sigma: float = 0.224e-6
    eta: float = 1.114e12
    beta: float = 0.2e-6
    E_c: float = roughness.composite_modulus(1.13e11, 0.26, 1.5e11, 0.25)
    zeta: float = 0.17


@dataclass
class Contact:
    """Equilibrium of one ring face: minimum film h0 [m], hydrodynamic and asperity loads
    [N/m], friction on the ring (+ toward the crankcase) [N/m], friction power [W/m],
    the film solution (None without sliding), and where the carried load acts: its
    axial position from the face centre, + toward the crankcase [m]
    (:func:`load_centre`)."""

    h0: float
    W_h: float
    W_a: float
    friction: float
    power: float
    film: ring_film.FilmSolution | None
    centre: float = 0.0


ASPERITY_NODES = 201


def asperity_load(profile: ring_film.FaceProfile, h0: float, s: Surfaces, n: int = ASPERITY_NODES) -> float:
    """Asperity contact load over the face [N/m]: the trapezoidal integral of
    :func:`ringfmu.physics.roughness.asperity_pressure` on n nodes."""
    return film_kernel.asperity_load(profile.width, profile.curvature, profile.offset,
                                     profile.taper, h0, s.sigma,
                                     roughness.asperity_prefactor(s.sigma, s.eta, s.beta, s.E_c), n)


def load_centre(profile: ring_film.FaceProfile, h0: float, W_h: float, W_a: float,
                film: ring_film.FilmSolution | None, U_down: float, s: Surfaces) -> float:
    """Axial position of the load the face carries (film and asperities) from the face
    centre, + toward the crankcase [m]: x_Fh and x_WA of seed 002 Eq. 7 in one, the
    lever of the face load in the ring's twist.  The film presses where it builds up,
    on the converging side of the barrel minimum, so its centre moves with the sliding
    direction; asperities press around the minimum.  The minimum when nothing is
    carried."""
    total = W_h + W_a
    if not total > 0.0:
        return profile.offset
    moment = 0.0
    if W_a > 0.0:
        moment += film_kernel.asperity_moment(
            profile.width, profile.curvature, profile.offset, profile.taper, h0, s.sigma,
            roughness.asperity_prefactor(s.sigma, s.eta, s.beta, s.E_c), ASPERITY_NODES)
    if film is not None and film.W != 0.0:
        half = 0.5 * profile.width
        # the film's moment is about its leading edge: the upper one when the liner runs
        # toward the crankcase past the ring, else the lower one
        moment += film.M - half * film.W if U_down >= 0.0 else half * film.W - film.M
    return moment / total


#: below this sliding speed the squeeze film of the approaching ring is resolved [m/s]
U_SQUEEZE = contact_kernel.U_SQUEEZE


def contact(profile, load, U_down, mu, p_top, p_bottom, h_in, s: Surfaces, h_max=50e-6,
            guess=None, h_prev=None, dt=None, alpha=0.0, lift_off=False) -> Contact:
    """Minimum film at which film and asperities carry ``load``.

    Parameters
    ----------
    profile : FaceProfile
        Ring face.
    load : float
        Radial face load to carry, above the linear gas pressure [N/m], > 0.
    U_down : float
        Liner speed relative to the ring, + toward the crankcase [m/s].
    mu : float
        Oil viscosity [Pa s].
    p_top, p_bottom : float
        Gas pressures at the upper and lower edge of the face [Pa].
    h_in : float
        Oil on the liner arriving at the leading edge [m].
    s : Surfaces
        Roughness and asperity data.
    h_max : float
        Largest film considered; a load still not reached there is an error [m].
    guess : float, optional
        Expected h0 (the last step's) [m]: the search starts in a bracket around it.
    h_prev, dt : float, optional
        Minimum film at the start of the step [m] and the step [s]: near the dead
        centres (|U| < U_SQUEEZE) the film then carries the load with its squeeze term,
        dh0/dt = (h0 - h_prev) / dt (implicit Euler), the squeeze-film dynamics that
        keeps the ring off the liner through the reversal.
    alpha : float
        Pressure-viscosity coefficient (Barus) [1/Pa].
    lift_off : bool
        A load the film carries above h_max even so (the gas pressure across a flooded
        or wetted face exceeds the local ring load: the face is pushed off the liner)
        gives a lifted face: h0 = h_max, no film, no load carried, instead of an error.
    """
    if not load > 0.0:
        raise ValueError(f"face load = {load:g} N/m must be positive: the ring has left the liner")
    P = _parameters(profile, load, U_down, mu, p_top, p_bottom, h_in, s, h_prev, dt, alpha)
    status, h0, W_h, W_a, film = contact_kernel.contact(P, -1.0 if guess is None else guess, h_max)
    if status == contact_kernel.TOO_THICK and lift_off:
        return Contact(h_max, 0.0, 0.0, 0.0, 0.0, None, profile.offset)
    if status == contact_kernel.TOO_THICK:
        raise ValueError(f"face load = {load:g} N/m is carried with more than {h_max:g} m of film")
    if status == contact_kernel.OVERLOAD:
        raise ValueError(f"face load = {load:g} N/m exceeds what asperities carry at 0.05 sigma")
    film = _film(film)
    sign = 1.0 if U_down > 0 else -1.0 if U_down < 0 else 0.0
    friction = (film.F if film else 0.0) + sign * s.zeta * W_a
    return Contact(h0, W_h, W_a, friction, abs(friction * U_down), film,
                   load_centre(profile, h0, W_h, W_a, film, U_down, s))


def _parameters(profile, load, U_down, mu, p_top, p_bottom, h_in, s: Surfaces, h_prev, dt, alpha):
    """contact_kernel's parameter vector; the squeeze term where the sliding is slow."""
    squeeze = bool(h_prev is not None and dt and abs(U_down) < U_SQUEEZE)
    return contact_kernel.parameters(
        profile.width, profile.curvature, profile.offset, profile.taper, load, U_down, mu, p_top,
        p_bottom, h_in, s.sigma, roughness.asperity_prefactor(s.sigma, s.eta, s.beta, s.E_c),
        h_prev if squeeze else 0.0, dt if squeeze else 0.0, squeeze, alpha, ring_film.N_GRID,
        ASPERITY_NODES)


def carried(profile, h0, U_down, mu, p_top, p_bottom, h_in, s: Surfaces, h_prev=None, dt=None,
            alpha=0.0):
    """Film and asperity loads [N/m] at the minimum film h0, and the film (None without
    one): what :func:`contact` balances against the load (its arguments), at a given h0."""
    P = _parameters(profile, 0.0, U_down, mu, p_top, p_bottom, h_in, s, h_prev, dt, alpha)
    W_h, W_a, film = contact_kernel.carried(P, h0)
    return W_h, W_a, _film(film)


def _film(parts):
    """The kernel's film tuple as a FilmSolution; None where it has none (first entry < 0)."""
    return ring_film.FilmSolution(*parts[1:]) if parts[0] >= 0 else None
