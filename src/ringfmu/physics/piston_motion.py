"""Piston secondary motion: the lateral displacement and tilt of the piston in its bore
clearance (issue 23; the formulation of Li, Rohde & Ezzat 1983 and Zhu, Cheng, Arai &
Hamai 1992, "A numerical analysis for piston skirts in mixed lubrication, Part I",
J. Tribol. 114, 553-562: a rigid piston and pin, two degrees of freedom).

Frame: x across the bore, + toward the thrust side (where the connecting rod presses the
piston in the expansion stroke; DESIGN.md measures phi from it), y along the bore, + up.
The pin sits ``pin_offset`` d toward the thrust side of the piston's axis (the offset of
CrankKinematics' slider-crank, seed 003 Eq. 3).  State: e, the lateral displacement of
the piston's axis at the pin, and beta, its tilt about the pin (+ turns the crown toward
the thrust side); a point of the piston y above the pin moves e + y beta.

Newton-Euler for piston and pin (pin at the pin axis, piston CG c_x toward thrust and
c_y above it, inertia I about its CG; small tilt, the primary acceleration a_p of
CrankKinematics, + toward the crankcase):

    (m_p + m_pin) e''  + m_p c_y beta''               = F_rod + F_skirt
    m_p c_y e''  + (I + m_p (c_x^2 + c_y^2)) beta''  = -d F_gas - m_p c_x a_p + M_skirt + M_f

with the rod's side force on the pin F_rod = -C sin(beta_rod) (CrankKinematics' rod
angle beta_rod; C, the rod's compression, from the axial balance
C cos(beta_rod) = F_gas + F_rings - F_skirt,y - (m_p + m_pin) a_p, where F_gas =
(p_cyl - p_case) A acts along the bore axis and F_rings is the rings' friction, handed to
the piston by their grooves; their moment about the pin cancels around the groove).
M_f is the moment of the skirt's axial friction F_skirt,y about the pin: it acts at the
skirt's surface, a bore radius off the axis (Zhu et al. 1992's friction moment), taken,
as F_skirt,y, from the sub-step before.  The rod is massless (its small end can be put into m_pin).

The skirt: two pads of half-angle ``skirt_arc`` about the thrust and anti-thrust lines,
from ``skirt_bottom`` to ``skirt_top`` (heights above the pin), a barrel profile that
drops by ``drop_top`` / ``drop_bottom`` from its apex, a rigid, fully flooded hydrodynamic
film (Li et al. 1983; the skirt's elastic deformation, Zhu et al. 1992, is left out) and
Greenwood-Tripp asperities where the gap closes: :mod:`.skirt_kernel`.

Time integration: linearly implicit Euler in the velocities, the film's squeeze damping
and the asperities' stiffness taken at the new velocities (the squeeze film goes as 1/h^3
and is what stops the piston's slap), sub-steps halved until the least film changes by
less than a third of itself in one.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import skirt_kernel

_OUT = 16


@dataclass(frozen=True)
class Piston:
    """Piston, pin and skirt (SI units; heights from the pin axis, + up)."""

    bore: float
    pin_offset: float
    m_piston: float
    m_pin: float
    inertia: float
    cg_height: float
    cg_offset: float
    skirt_top: float
    skirt_bottom: float
    skirt_arc: float
    clearance: float
    apex: float
    drop_top: float
    drop_bottom: float
    mu: float
    sigma: float
    asperity: float  # Greenwood-Tripp prefactor [Pa] (roughness.asperity_prefactor)
    zeta: float
    n_axial: int = 21
    n_arc: int = 11

    @property
    def area(self) -> float:
        return 0.25 * math.pi * self.bore**2

    @property
    def mass_matrix(self) -> np.ndarray:
        m, c_y, c_x = self.m_piston, self.cg_height, self.cg_offset
        return np.array([[m + self.m_pin, m * c_y],
                         [m * c_y, self.inertia + m * (c_x**2 + c_y**2)]])

    def nodes(self):
        """Axial nodes, the profile's drop and slope there, circumferential nodes."""
        y = np.linspace(self.skirt_bottom, self.skirt_top, self.n_axial)
        reach = np.where(y >= self.apex, self.skirt_top - self.apex, self.apex - self.skirt_bottom)
        drop_end = np.where(y >= self.apex, self.drop_top, self.drop_bottom)
        u = (y - self.apex) / reach
        drop = drop_end * u**2
        slope = 2.0 * drop_end * u / reach
        psi = np.linspace(-self.skirt_arc, self.skirt_arc, self.n_arc)
        return y, drop, slope, psi


@dataclass
class State:
    """Secondary motion: e [m], beta [rad] and their rates."""

    e: float = 0.0
    beta: float = 0.0
    e_dot: float = 0.0
    beta_dot: float = 0.0


@dataclass(frozen=True)
class Loads:
    """The piston's loads over a step: cylinder and crankcase pressure [Pa], the primary
    acceleration a_p and sliding speed v_p (+ toward the crankcase) [m/s2, m/s], the rod
    angle [rad] (CrankKinematics) and the rings' summed friction force on the piston
    [N] (+ toward the crankcase)."""

    p_cyl: float
    p_case: float
    a_p: float
    v_p: float
    beta_rod: float
    F_rings: float = 0.0


class Skirt:
    """The two pads of a piston, evaluated at a state."""

    def __init__(self, piston: Piston):
        self.piston = piston
        self.y, self.drop, self.slope, self.psi = piston.nodes()
        self.out = {+1: np.zeros(_OUT), -1: np.zeros(_OUT)}

    def evaluate(self, s: State, e_dot: float, beta_dot: float, U: float) -> dict:
        p = self.piston
        for side, out in self.out.items():
            out[10] = p.zeta
            skirt_kernel.pad(self.y, self.psi, self.drop, self.slope, p.clearance, 0.5 * p.bore,
                             side, s.e, s.beta, e_dot, beta_dot, U, p.mu, p.sigma, p.asperity, out)
        return self.out


def external(piston: Piston, loads: Loads, skirt_axial: tuple[float, float]) -> np.ndarray:
    """Generalised forces of gas, rod, inertia and the skirt's axial friction on (e, beta):
    the first is the rod's side force on the pin [N] (+ toward thrust), the second the
    moment about the pin [N m].  ``skirt_axial``: the skirt's axial friction on the
    piston [N] (+ up) and its moment about the pin [N m] (M_f, Zhu et al. 1992's friction
    moment), from the sub-step before."""
    F_axial_skirt, M_axial_skirt = skirt_axial
    F_gas = (loads.p_cyl - loads.p_case) * piston.area
    m = piston.m_piston + piston.m_pin
    C_axial = F_gas + loads.F_rings - F_axial_skirt - m * loads.a_p
    F_rod = -C_axial * math.tan(loads.beta_rod)
    M = (-piston.pin_offset * F_gas - piston.m_piston * piston.cg_offset * loads.a_p
         + M_axial_skirt)
    return np.array([F_rod, M])


def axial(out) -> tuple[float, float]:
    """The pads' axial friction force on the piston [N] (+ up) and its moment about the pin."""
    return sum(o[10] for o in out.values()), sum(o[14] for o in out.values())


def _skirt_terms(out) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    F = np.zeros(2)
    D = np.zeros((2, 2))
    K = np.zeros((2, 2))
    for o in out.values():
        F += o[0:2]
        D += np.array([[o[2], o[3]], [o[4], o[5]]])
        K += np.array([[o[6], o[7]], [o[8], o[9]]])
    return F, D, K


def _pads_at(skirt: Skirt, s: State, e_dot: float, beta_dot: float, U: float) -> dict:
    """The pads' results at a state and velocities, a copy (Skirt.evaluate reuses its arrays)."""
    return {k: o.copy() for k, o in skirt.evaluate(s, e_dot, beta_dot, U).items()}


def substep(skirt: Skirt, s: State, loads: Loads, dt: float, skirt_axial: tuple[float, float],
            at_s: dict) -> tuple[State, dict]:
    """One linearly implicit Euler step of length dt [s] from s, whose pads at its own
    velocities are ``at_s``; returns the new state and the pads' results at it."""
    piston = skirt.piston
    Mm = piston.mass_matrix
    f_ext = external(piston, loads, skirt_axial)
    v = np.array([s.e_dot, s.beta_dot])
    out = at_s
    for k in range(2):  # the cavitated region at the new velocities
        if k:
            out = skirt.evaluate(s, v[0], v[1], loads.v_p)
        F, D, K = _skirt_terms(out)
        F0 = F - D @ v  # the film's force at zero secondary velocity, on these nodes
        A = Mm / dt - D - dt * K
        v = np.linalg.solve(A, Mm @ np.array([s.e_dot, s.beta_dot]) / dt + f_ext + F0)
    new = State(s.e + dt * v[0], s.beta + dt * v[1], float(v[0]), float(v[1]))
    return new, _pads_at(skirt, new, new.e_dot, new.beta_dot, loads.v_p)


def least_film(out) -> float:
    return min(o[11] for o in out.values())


def advance(skirt: Skirt, s: State, loads: Loads, h: float, dt_max: float,
            max_substeps: int = 4096) -> tuple[State, dict, tuple[float, float], int]:
    """Advance the state over h [s] in sub-steps of at most dt_max, halved where the least
    film would change by more than a third of itself.  Returns (state, pads, the skirt's
    axial friction and its moment at the end (:func:`axial`), sub-steps taken);
    RuntimeError past ``max_substeps`` and where the skirt would reach through the liner
    (no film is left to model there)."""
    t, n, dt = 0.0, 0, min(dt_max, h)
    out = _pads_at(skirt, s, s.e_dot, s.beta_dot, loads.v_p)
    h0, skirt_axial = least_film(out), axial(out)
    while t < h * (1.0 - 1e-12):
        dt = min(dt, h - t)
        new, out_new = substep(skirt, s, loads, dt, skirt_axial, out)
        h1 = least_film(out_new)
        if abs(h1 - h0) > max(h0, piston_floor(skirt)) / 3.0 and dt > h * 1e-6:
            dt *= 0.5
            continue
        if h1 < 0.0:
            raise RuntimeError(f"the skirt reaches through the liner (least film {h1:.3g} m): "
                               f"the side force exceeds what the skirt's film and asperities carry")
        s, out, h0 = new, out_new, h1
        skirt_axial = axial(out)
        t += dt
        n += 1
        if n > max_substeps:
            raise RuntimeError(f"the piston's secondary motion took more than {max_substeps} "
                               f"sub-steps in a step of {h:g} s (least film {h1:.3g} m)")
        dt = min(dt_max, 2.0 * dt)
    return s, out, skirt_axial, n


def piston_floor(skirt: Skirt) -> float:
    """A film below which a third of itself is no step limit: a tenth of the roughness."""
    return 0.1 * skirt.piston.sigma
