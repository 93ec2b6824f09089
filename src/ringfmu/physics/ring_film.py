"""Oil film between a ring face and the liner: average Reynolds equation, one dimension.

Patir-Cheng average Reynolds equation with the squeeze term (seed 001 Eq. 4, seed 002
Eq. 1, seed 004 Eq. 4) in the ring frame, the liner sliding at U along the face
coordinate xi (from the leading edge, where the liner's oil arrives):

    q(xi) = -phi_x h^3 / (12 mu) dp/dxi + U (h + sigma phi_s) / 2,   dq/dxi = -dh0/dt,

so q is linear in xi and dp/dxi follows pointwise; the pressure is its integral.  The
wetted region [xi1, xi2] ends with the Reynolds exit condition, p = p2 and dp/dxi = 0
at xi2.  Its inlet is the leading edge when the oil in front suffices (flooded; the
excess is scraped and accumulates in front of the ring), or the meniscus where the
arriving flux U h_in is exactly what the gap takes (partially flooded, seed 000 Eq. 2-5
and Fig. 7-8, seed 002 §3.5).  Mass balance: oil arriving = oil passing (left on the
liner, h_left = q / U) + oil scraped.

For a smooth parabolic face, flooded, without squeeze, the closed form of seed 000
Eq. 3 (substitution x = sqrt(h0/a) tan theta) is :func:`parabolic_exit`; the numerical
solve must agree with it (tests).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from . import film_kernel, roughness

N_GRID = 401


@dataclass(frozen=True)
class FaceProfile:
    """Barrel (parabolic) ring face with offset.

    Parameters
    ----------
    width : float
        Axial width b of the running face [m].
    curvature : float
        Parabolic coefficient a of h = h0 + a (x - x_min)^2 [1/m].
    offset : float
        Position of the profile minimum from the face centre toward the crankcase [m].
    taper : float
        Slope by which the face recedes above its minimum (taper-faced rings) [-].
    """

    width: float
    curvature: float
    offset: float = 0.0
    taper: float = 0.0

    def gap(self, xi, h0, reverse=False):
        """Gap at face coordinate xi from the leading edge [m]; ``reverse`` when the
        leading edge is the lower (crankcase-side) edge."""
        x = xi - 0.5 * self.width  # from the centre, toward the trailing edge
        x_min = -self.offset if reverse else self.offset
        h = h0 + self.curvature * (x - x_min) ** 2
        if self.taper:
            above = (x - x_min) if reverse else (x_min - x)  # distance above the minimum
            h = h + self.taper * np.maximum(above, 0.0)
        return h


@dataclass
class FilmSolution:
    """Per unit circumference: flux q [m^2/s] (ring frame), wetted region xi1..xi2 [m],
    hydrodynamic load above the linear gas pressure W [N/m], viscous friction on the
    ring in the liner's direction F [N/m], oil left on the liner h_left [m], scraped
    flux [m^2/s], peak film pressure [Pa]."""

    q: float
    xi1: float
    xi2: float
    W: float
    F: float
    h_left: float
    scraped: float
    p_max: float


def _gap_and_factors(profile, xi, h0, sigma, reverse):
    """Gap h, pressure flow factor phi_x and sigma phi_s at the face nodes xi."""
    h = profile.gap(xi, h0, reverse)
    if sigma > 0.0:
        H = np.maximum(h / sigma, roughness.H_MIN)
        return h, roughness.phi_x(H), sigma * roughness.phi_s(H)
    return h, 1.0, 0.0


def _pressure(profile, h0, U, hdot, mu, sigma, p1, xi1, q1, reverse, alpha=0.0, n=N_GRID):
    xi = np.linspace(xi1, profile.width, n)
    h, px, hs = _gap_and_factors(profile, xi, h0, sigma, reverse)
    q = q1 - hdot * (xi - xi1)
    dp = 12.0 * mu * (0.5 * U * (h + hs) - q) / (px * h**3)
    p = p1 + np.concatenate([[0.0], np.cumsum(0.5 * (dp[1:] + dp[:-1]) * np.diff(xi))])
    if alpha:  # Barus viscosity: p above is the reduced pressure of the isoviscous problem
        p, dp = _barus(p, dp, p1, alpha)
    return xi, h, dp, p


def _barus(p_iso, dp_iso, p1, alpha):
    """Real pressure and gradient from the reduced (isoviscous) ones for mu = mu1 e^(alpha (p - p1))."""
    arg = 1.0 - alpha * (p_iso - p1)
    # beyond 1/alpha the viscosity locks: a trial flux of the root search gets a huge pressure
    ok = arg > 0.0
    safe = np.where(ok, arg, 1.0)
    return np.where(ok, p1 - np.log(safe) / alpha, 1e30), np.where(ok, dp_iso / safe, 1e30)


def _exit(xi, dp, p):
    """Reynolds exit: first point after the pressure peak where dp/dxi turns positive
    again (the film ruptures), else the trailing edge."""
    neg = dp < 0.0
    if not neg.any():
        return len(xi) - 1
    first_neg = int(np.argmax(neg))
    after = np.flatnonzero(~neg[first_neg:])
    return first_neg + int(after[0]) if after.size else len(xi) - 1


def _mismatch(profile, h0, U, hdot, mu, sigma, p1, p2, xi1, q1, reverse, alpha=0.0):
    xi, h, dp, p = _pressure(profile, h0, U, hdot, mu, sigma, p1, xi1, q1, reverse, alpha)
    k = _exit(xi, dp, p)
    return p[k] - p2, (xi, h, dp, p, k)


UNTOUCHED = "untouched"  # the liner's oil passes the face without a film


def _inlet(args, h_in, rev, alpha):
    """Inlet position xi1 and flux q1 of the film, or UNTOUCHED, by root search on the
    exit mismatch: where the direct solution (:func:`_direct`) does not apply."""
    profile, h0, U, hdot, mu, sigma, p_lead, p_trail = args
    # flooded inlet: the flux the gap takes with its inlet at the leading edge
    h_edge = profile.gap(0.0, h0, rev)
    # squeeze, or a higher gas pressure behind the face, can push oil out backwards at the
    # inlet: the flux may be negative there (bounded by Poiseuille flow through the edge gap)
    back = max(p_trail - p_lead, 0.0) * h_edge**3 / (12.0 * mu * 0.5 * profile.width)
    q_lo = -abs(hdot) * profile.width - back
    q_hi = 0.75 * U * h_edge + abs(hdot) * profile.width
    f = lambda q1: _mismatch(*args, 0.0, q1, rev, alpha)[0]
    f_lo, f_hi = f(q_lo), f(q_hi)
    q_flooded = (brentq(f, q_lo, q_hi, xtol=1e-20, rtol=1e-10)
                 if np.sign(f_lo) != np.sign(f_hi) else q_hi)
    supply = U * h_in
    x_min = min(max(0.5 * profile.width + (-profile.offset if rev else profile.offset), 0.0),
                profile.width)
    if q_flooded <= supply:
        return 0.0, q_flooded
    if 2.0 * h_in <= profile.gap(x_min, h0, rev) or x_min == 0.0:
        return UNTOUCHED  # the liner's oil is thinner than half the gap
    # partially flooded: the meniscus moves in until the gap takes just the supply
    g = lambda x1: _mismatch(*args, x1, supply, rev, alpha)[0]
    xs = np.linspace(0.0, x_min, 17)
    gs = [g(x) for x in xs]
    change = [j for j in range(16) if np.sign(gs[j]) != np.sign(gs[j + 1]) or gs[j] == 0.0]
    if not change:  # no meniscus position balances
        return UNTOUCHED
    j = change[0]
    return brentq(g, xs[j], xs[j + 1], xtol=1e-15, rtol=1e-12), supply


def _direct(profile, h0, U, hdot, mu, sigma, p_lead, p_trail, h_in, rev, alpha):
    """The film without root searches (:func:`ringfmu.physics.film_kernel.direct_film`).

    With q(xi) = q1 - hdot xi, dp/dxi = w (s - q1), s = a + hdot xi (w = 12 mu /
    (phi_x h^3), a = U (h + sigma phi_s) / 2): the pressure is C(xi) - q1 B(xi), with C,
    B the integrals of w s and w, linear in q1.  Where s has a single valley the Reynolds
    exit lies on its rising side, at the node where s = q1, so the exit condition of the
    flooded film reads G_j = C_j - s_j B_j - (p2 - p1) = 0, G falling along the rising
    side, interpolated between nodes (no rupture on the face: q1 = (C_L - drop) / B_L).
    The meniscus of the partially flooded film follows the same way through the level
    L = q1 + hdot xi1, the first sign change from the leading edge of
    R_k - R(xi1) - L (B_k - B(xi1)) - drop.  Returns the kernel's (status, q1, xi1,
    xi2, W, F, h_left, scraped, p_max); status FALLBACK where s has several valleys or
    the exit misses p2 by more than 2 % of the pressure range."""
    return film_kernel.direct_film(profile.width, profile.curvature, profile.offset,
                                   profile.taper, h0, U, hdot, mu, sigma, p_lead, p_trail,
                                   h_in, rev, alpha, N_GRID)


def _untouched(profile, supply, h_in, p_lead, p_trail):
    """The liner's oil passes the face without forming a film."""
    return FilmSolution(q=supply, xi1=profile.width, xi2=profile.width, W=0.0, F=0.0,
                        h_left=h_in, scraped=0.0, p_max=max(p_lead, p_trail))


def solve(profile: FaceProfile, h0: float, U: float, mu: float, p_lead: float, p_trail: float,
          h_in: float, hdot: float = 0.0, sigma: float = 0.0, reverse: bool = False,
          alpha: float = 0.0) -> FilmSolution:
    """Steady (plus squeeze) film of a ring face.

    Parameters
    ----------
    profile : FaceProfile
        Ring face.
    h0 : float
        Minimum gap [m], > 0.
    U : float
        Speed of the liner relative to the ring along the face, from the leading edge
        (> 0) [m/s].  The caller mirrors the face for the other direction.
    mu : float
        Viscosity [Pa s].
    p_lead, p_trail : float
        Gas pressures at the leading and trailing edge [Pa].
    h_in : float
        Oil on the liner arriving at the leading edge (film thickness) [m].
    hdot : float
        d h0 / dt, negative when the ring approaches the liner [m/s].
    sigma : float
        Composite roughness; 0 for smooth surfaces (no flow factors) [m].
    reverse : bool
        The leading edge is the lower (crankcase-side) edge of the face.
    alpha : float
        Pressure-viscosity coefficient of Barus' law, mu the viscosity at p_lead [1/Pa].

    Returns
    -------
    FilmSolution
    """
    if not (h0 > 0.0 and U >= 0.0 and mu > 0.0):
        raise ValueError(f"film needs h0 > 0, U >= 0, mu > 0; got h0 = {h0:g}, U = {U:g}, mu = {mu:g}")
    rev = reverse
    supply = U * h_in
    status, *values = _direct(profile, h0, U, hdot, mu, sigma, p_lead, p_trail, h_in, rev, alpha)
    if status == film_kernel.FILM:
        return FilmSolution(*values)
    if status == film_kernel.UNTOUCHED:
        return _untouched(profile, supply, h_in, p_lead, p_trail)
    args = (profile, h0, U, hdot, mu, sigma, p_lead, p_trail)
    inlet = _inlet(args, h_in, rev, alpha)
    if inlet is UNTOUCHED:
        return _untouched(profile, supply, h_in, p_lead, p_trail)
    arrays = _mismatch(*args, *inlet, rev, alpha)[1]
    xi1, q1 = inlet
    xi, h, dp, p, k = arrays
    xi, h, dp, p = xi[:k + 1], h[:k + 1], dp[:k + 1], p[:k + 1]
    # load above the gas pressure, varying linearly over the face from p_lead to p_trail
    lin = p_lead + (p_trail - p_lead) * xi / profile.width
    W = float(np.trapezoid(p - lin, xi)) + film_kernel.gas_outside(profile.width, xi1, xi[-1], p_lead, p_trail)
    mu_p = mu * np.exp(np.minimum(alpha * (p - p_lead), 50.0)) if alpha else mu  # lock: capped
    tau = mu_p * U / h + 0.5 * h * dp  # shear on the ring surface in the liner direction
    F = float(np.trapezoid(tau, xi))
    q_exit = q1 - hdot * (xi[-1] - xi1)
    return FilmSolution(q=q1, xi1=xi1, xi2=float(xi[-1]), W=W, F=F,
                        h_left=q_exit / U if U > 0.0 else h_in,
                        scraped=supply - q1, p_max=float(p.max()))


#: above this h0 / sigma the flow factors differ from 1 by < 3 %: the smooth closed form serves
SMOOTH_H = 6.0


def solve_sliding(profile: FaceProfile, h0: float, U_down: float, mu: float, p_top: float,
                  p_bottom: float, h_in: float, hdot: float = 0.0, sigma: float = 0.0,
                  alpha: float = 0.0):
    """Film for a liner sliding at U_down relative to the ring, + toward the crankcase
    (the piston moving up): the oil then arrives at the upper edge.  Returns the
    FilmSolution with F signed as the friction on the ring, + toward the crankcase.

    The closed form of seed 000 Eq. 3-5 (:func:`solve_closed_form`) serves where it
    applies: no squeeze and h0 > SMOOTH_H sigma; elsewhere the numerical solve.
    """
    down = U_down >= 0.0
    args = (profile, h0, abs(U_down), mu, p_top if down else p_bottom,
            p_bottom if down else p_top, h_in)
    if hdot == 0.0 and U_down != 0.0 and h0 > SMOOTH_H * sigma and not profile.taper:
        sol = solve_closed_form(*args, reverse=not down, alpha=alpha)
    else:
        sol = solve(*args, hdot, sigma, reverse=not down, alpha=alpha)
    sol.F = sol.F if down else -sol.F
    return sol


_GL_X, _GL_W = np.polynomial.legendre.leggauss(24)


def solve_closed_form(profile: FaceProfile, h0: float, U: float, mu: float, p_lead: float,
                      p_trail: float, h_in: float, reverse: bool = False,
                      alpha: float = 0.0) -> FilmSolution:
    """Smooth parabolic film in closed form (seed 000 Eq. 3-5), flooded or starved.

    With x = s tan(theta), s = sqrt(h0/a), h = h0 sec^2(theta):
    p(theta) = p1 + 6 mu U s [(I2(t) - I2(t1)) / h0^2 - h* (I4(t) - I4(t1)) / h0^3],
    I2 = t/2 + sin(2t)/4, I4 = 3t/8 + sin(2t)/4 + sin(4t)/32, h* = 2 q / U.  Flooded:
    t1 at the leading edge, the Reynolds exit t2 where sec^2(t2) = h*/h0 and p = p2
    (seed 000 Eq. 3 with the pressure difference as its P-bar); when no exit lies on the
    face the film runs to the trailing edge.  Starved: h* = 2 h_in fixes t2 and the
    meniscus t1 follows from p(t2) = p2 (seed 000 Eq. 4-5).  Same arguments and result
    as :func:`solve`, smooth surfaces, no squeeze.
    """
    status, *values = film_kernel.closed_form_film(
        profile.width, profile.curvature, profile.offset, h0, U, mu, p_lead, p_trail, h_in,
        reverse, alpha, _GL_X, _GL_W)
    if status == film_kernel.UNTOUCHED:
        return _untouched(profile, U * h_in, h_in, p_lead, p_trail)
    return FilmSolution(*values)


def parabolic_exit(theta1: float) -> float:
    """Exit angle theta2 of a flooded smooth parabolic film with p = p2 = p1, seed 000 Eq. 3.

    With x = sqrt(h0/a) tan(theta) the Reynolds exit condition gives
    1 + tan^2(theta2) = 8 (sin 2t2 - sin 2t1 + 2 (t2 - t1)) /
                        (12 (t2 - t1) + 8 (sin 2t2 - sin 2t1) + sin 4t2 - sin 4t1).
    """
    def f(t2):
        num = 8.0 * (math.sin(2 * t2) - math.sin(2 * theta1) + 2.0 * (t2 - theta1))
        den = (12.0 * (t2 - theta1) + 8.0 * (math.sin(2 * t2) - math.sin(2 * theta1))
               + math.sin(4 * t2) - math.sin(4 * theta1))
        return 1.0 + math.tan(t2) ** 2 - num / den

    return brentq(f, 1e-9, 0.5 * math.pi - 1e-9, xtol=1e-15)


def parabolic_closed_form(h0, a, x_in, U, mu):
    """Flux, exit position and load of a flooded smooth parabolic film h = h0 + a x^2,
    inlet at x_in < 0 with p = 0 there and at the Reynolds exit (seed 000 Eq. 3).

    Returns
    -------
    q : float
        Flux [m^2/s].
    x_exit : float
        Exit position [m].
    W : float
        Load per unit length [N/m], the integral of the analytic pressure.
    """
    s = math.sqrt(h0 / a)
    t1 = math.atan(x_in / s)
    t2 = parabolic_exit(t1)
    h_star = h0 * (1.0 + math.tan(t2) ** 2)

    def p(theta):  # 6 mu U [int dx/h^2 - h* int dx/h^3] from t1
        I2 = lambda t: 0.5 * t + 0.25 * math.sin(2 * t)
        I4 = lambda t: 3.0 * t / 8.0 + 0.25 * math.sin(2 * t) + math.sin(4 * t) / 32.0
        return 6.0 * mu * U * s * ((I2(theta) - I2(t1)) / h0**2 - h_star * (I4(theta) - I4(t1)) / h0**3)

    from scipy.integrate import quad

    W = quad(lambda t: p(t) * s / math.cos(t) ** 2, t1, t2, epsabs=0.0, epsrel=1e-12)[0]
    return 0.5 * U * h_star, s * math.tan(t2), W
