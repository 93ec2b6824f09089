"""Axial motion, twist and radial face load of one ring in its groove (per unit circumference).

Sources: seed 002 Eq. 4-8 and seed 004 Eq. 10-13 (force and moment balances of the
ring cross-section), seed 001 §2.1 and seed 004 Fig. 4 (gas pressure on the flanks).

Forces, positive toward the crankcase, per unit circumference [N/m]:

* gas on the flanks: each flank sees a pressure varying linearly across the ring's
  radial width w, from the groove (behind) pressure at the inner edge to the land
  pressure at the outer edge, on the contact flank as on the open one, so
  ``F_gas = w (p_above - p_below) / 2``;
* inertia in the piston frame, ``m' (g - a_p)`` with m' = rho h w and a_p positive
  toward the crankcase;
* ring-liner friction (an input, positive toward the crankcase).

Seated on a flank the ring stays while the groove reaction keeps its sign (seed 002
Eq. 5, seed 004 Eq. 11); when it changes sign the ring lifts and moves by
``m' d2x/dt2 = -F_down - F_squeeze`` (seed 002 Eq. 6, seed 004 Eq. 12), x the lift,
until it reaches the other flank, i.e. until the gap to it is down to the flank
roughness sigma and asperities touch.  Oil on the flank it approaches damps the motion
as a squeeze film between parallel plates, ``F = mu b^3 (dx/dt) / (gap + sigma)^3``,
once the gap is below the oil film on the flank, over the wetted part b of the width
(flanks are partly wetted; b = 0.3 w by default, a chosen value);
the film it leaves cavitates and holds nothing back (half-Sommerfeld); the landing is
inelastic.

Twist about the centroid (seed 002 Eq. 7, seed 004 Eq. 13), positive when the inner
edge turns up: moments of the flank gas distributions, +(p_above - p_behind) w^2/12
and -(p_below - p_behind) w^2/12, of the face's gas pressure falling from p_above at its
upper edge to p_below at its lower one, -(p_above - p_below) h^2/12 (it pushes the
upper part of the face in harder; what the film carries is counted above it, in the
radial load), of friction at the face, +F_fric w/2, and of the
radial face load acting a distance e below the centroid, +F_radial e (e where the film
and the asperities press: the barrel minimum shifted by the lubrication's load centre,
seed 002 Eq. 7's F_h (x_S - x_Fh) + W_A (x_S - x_WA)); on a seated ring
the flank contact reacts up to R w / 2 of it.  theta = theta_0 + M / K with the
torsional stiffness of seed 002 Eq. 8, K = E h^3 ln(D/d) / (3 (D + d)), and the
groove geometry limits |theta| <= clearance / w.

Radial face load (what the oil film and asperities carry above the gas pressure that
varies linearly over the face from p_above to p_below): elastic tension 2 F_t / B plus
the back pressure over the ring height minus the mean face gas pressure,
``F_radial = 2 F_t / B + h (p_behind - (p_above + p_below) / 2)``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from . import axial_kernel

G = 9.80665
LOWER, FREE, UPPER = axial_kernel.LOWER, axial_kernel.FREE, axial_kernel.UPPER


@dataclass(frozen=True)
class RingSection:
    """Cross-section and material of a ring.

    Parameters
    ----------
    bore : float
        Cylinder bore, the ring's outer diameter in the bore [m].
    height, width : float
        Axial height h and radial width w [m].
    clearance : float
        Axial clearance in the groove [m].
    density : float
        Material density [kg/m^3].
    youngs_modulus : float
        Young's modulus E [Pa].
    tangential_force : float
        Tangential force F_t closing the ring to its nominal end gap [N].
    pretwist : float
        Static twist theta_0 of the free ring in the groove [rad].
    face_offset : float
        Axial distance of the face load centre below the centroid [m]: the barrel
        minimum of the untwisted ring; :class:`Loads` ``load_shift`` moves it to where
        film and asperities press (seed 002 Eq. 7's x_Fh, x_WA), from the twisted
        barrel's minimum.
    face_radius : float
        Barrel radius R of the face [m] (0: none): a twist theta turns the barrel's
        minimum, and with it the face load, R theta up (seed 002 §3.4: "the ring twist
        has a strong influence on the shape of the gap").
    flank_viscosity : float
        Viscosity of the oil on the flanks [Pa s]; 0 turns the squeeze damping off.
    flank_roughness : float
        Composite roughness of ring and groove flanks [m].
    flank_oil : float
        Oil film on the groove flanks [m]: the squeeze film forms once the gap is
        smaller than it.
    flank_wetted : float
        Fraction of the ring width the flank oil wets; the squeeze film acts over it [-].
    land_pitch : float
        Axial distance between the centres of two lands on the face (a two-land oil
        control ring) [m]: the film's twist moment (:class:`Loads` ``twist_stiffness``)
        is at most the whole face load on one land, F_r p / 2; 0: one face.
    """

    bore: float
    height: float
    width: float
    clearance: float
    density: float = 7300.0
    youngs_modulus: float = 1.15e11
    tangential_force: float = 15.0
    pretwist: float = 0.0
    face_offset: float = 0.0
    face_radius: float = 0.0  # barrel radius R: a twist theta moves the minimum R theta up
    flank_viscosity: float = 5e-3
    flank_roughness: float = 1e-6
    flank_oil: float = 3e-6
    flank_wetted: float = 0.3
    land_pitch: float = 0.0

    @property
    def mass_per_length(self) -> float:
        """m' [kg/m]."""
        return self.density * self.height * self.width

    @property
    def torsional_stiffness(self) -> float:
        """K of seed 002 Eq. 8 [N m / m per rad]."""
        D, d = self.bore, self.bore - 2.0 * self.width
        return self.youngs_modulus * self.height**3 * math.log(D / d) / (3.0 * (D + d))

    @property
    def tension_load(self) -> float:
        """Elastic radial load of the closed ring per unit circumference, 2 F_t / B [N/m]."""
        return 2.0 * self.tangential_force / self.bore


def tangential_force_from_free_gap(youngs_modulus, height, width, bore, free_gap, end_gap):
    """Tangential force of a thin curved beam closed from its free gap [N].

    For the free shape that presses uniformly on a round bore, closing the gap by
    m = free_gap - end_gap takes F_t = E I m / (3 pi r^3), I = h w^3 / 12, r the
    radius of the neutral axis (thin curved beam; e.g. Prescott, Applied Elasticity).
    """
    r = 0.5 * (bore - width)
    inertia = height * width**3 / 12.0
    return youngs_modulus * inertia * (free_gap - end_gap) / (3.0 * math.pi * r**3)


@dataclass
class AxialState:
    """Lift of the centroid from the lower-flank seat, its velocity, and the seat."""

    x: float = 0.0
    v: float = 0.0
    seat: int = LOWER


@dataclass(frozen=True)
class Loads:
    """What acts on the ring during a step."""

    p_above: float
    p_below: float
    p_behind: float
    a_piston: float
    friction: float
    load_shift: float = 0.0  # where the face load acts, from face_offset, + toward the crankcase
    # two lands on one body (physics.twin_land): the twist at which they carry half the
    # load each [rad], and the film's moment per radian off it [N m/m per rad]
    twist_neutral: float = 0.0
    twist_stiffness: tuple = (0.0, 0.0)  # for twists above and below twist_neutral


def axial_force(ring: RingSection, loads: Loads) -> float:
    """Net axial force toward the crankcase without groove contact [N/m]."""
    return (ring.width * (loads.p_above - loads.p_below) / 2.0
            + ring.mass_per_length * (G - loads.a_piston) + loads.friction)


def radial_load(ring: RingSection, loads: Loads) -> float:
    """Radial face load the film and asperities carry [N/m]."""
    return ring.tension_load + ring.height * (loads.p_behind - 0.5 * (loads.p_above + loads.p_below))


def twist(ring: RingSection, loads: Loads, reaction: float):
    """Twist angle [rad] and whether the groove limits it: seed 002 Eq. 7, the moment
    of the gas on the ring's sides, of the friction and of the face load, against K theta
    (Eq. 8) beyond what the groove reaction's friction holds.  The face load's lever is
    face_offset + load_shift - R theta (the twisted barrel's minimum), so the twist is
    solved with the stiffness F_r R beside K: at full load F_r R / K reaches some 20, and
    a lever lagged one step behind the twist would not settle.  So is the film moment of
    two lands on one body, -S (theta - theta_n) (:mod:`.twin_land`: ``twist_stiffness`` S
    about ``twist_neutral`` theta_n, one S above it and one below), capped at F_r p / 2,
    the whole load on one land.

    Parameters
    ----------
    ring : RingSection
        The ring.
    loads : Loads
        Pressures, acceleration, friction.
    reaction : float
        Magnitude of the groove reaction of a seated ring, 0 when free [N/m].
    """
    w, h = ring.width, ring.height
    F_r = radial_load(ring, loads)
    # the moment at theta = 0; the face load's lever shortens by R theta as the twist turns
    # the barrel's minimum up (seed 002: "the ring twist has a strong influence on the shape
    # of the gap"), a stiffness F_r R beside K, taken implicitly (F_r R / K reaches 20)
    A = ((loads.p_above - loads.p_behind) * w * w / 12.0
         - (loads.p_below - loads.p_behind) * w * w / 12.0
         - (loads.p_above - loads.p_below) * h * h / 12.0
         + loads.friction * w / 2.0
         + F_r * (ring.face_offset + loads.load_shift))
    B = max(F_r, 0.0) * ring.face_radius
    K, r, pre = ring.torsional_stiffness, abs(reaction) * w / 2.0, ring.pretwist
    theta_n, cap = loads.twist_neutral, max(F_r, 0.0) * ring.land_pitch / 2.0

    def film(theta):  # the lands' moment resisting a twist off theta_n
        S = loads.twist_stiffness[0 if theta > theta_n else 1]
        return min(max(S * (theta - theta_n), -cap), cap)

    held = A - B * pre - film(pre)  # the moment at the pretwist
    if abs(held) <= r:
        theta = pre
    else:
        # K (theta - pre) + B theta + film(theta) = A -+ r: monotone in theta, linear on
        # each side of theta_n until the film's moment reaches its cap
        rhs = K * pre + A - math.copysign(r, held)
        S = loads.twist_stiffness[0 if rhs > (K + B) * theta_n else 1]
        theta = (rhs + S * theta_n) / (K + B + S)
        if abs(S * (theta - theta_n)) > cap:
            theta = (rhs - math.copysign(cap, theta - theta_n)) / (K + B)
    limit = ring.clearance / w
    if abs(theta) > limit:
        return math.copysign(limit, theta), True
    return theta, False


def lift_range(ring: RingSection, theta: float):
    """Centroid lift on the lower and on the upper flank of a ring twisted by theta [m]."""
    half = 0.5 * ring.width * abs(theta)
    return half, ring.clearance - half


def seat_position(ring: RingSection, state: AxialState, theta: float) -> float:
    """Centroid lift of the state with the twist theta: on its flank when seated, else
    inside the range that twist leaves [m]."""
    lo, hi = lift_range(ring, theta)
    if state.seat == LOWER:
        return lo
    if state.seat == UPPER:
        return hi
    return min(max(state.x, lo), hi)


def advance(ring: RingSection, state: AxialState, H: float, loads: Loads, theta: float,
            max_events: int = 100) -> AxialState:
    """Advance the axial motion by H [s] with the loads held constant.

    The lift range is [w|theta|/2, clearance - w|theta|/2]: a twisted ring rests on an
    edge.  Free motion is integrated by the SDIRK2 scheme of :mod:`.stiff` (exact for
    a constant force) in adaptive substeps; a flank is reached by refining the last
    substep onto it (secant steps), then the ring is seated.
    """
    lo, hi = lift_range(ring, theta)
    x, v, seat = seat_position(ring, state, theta), state.v, state.seat  # twist moves the seats
    x, v, seat, ok = axial_kernel.advance(
        float(x), float(v), int(seat), float(H), float(axial_force(ring, loads)),
        float(ring.mass_per_length), float(lo), float(hi),
        tuple(float(q) for q in (ring.flank_roughness, ring.flank_oil, ring.flank_viscosity,
                                 ring.flank_wetted, ring.width, ring.clearance)))
    if not ok:
        raise RuntimeError("ring axial motion: substep limit reached")
    return AxialState(x, v, seat)
