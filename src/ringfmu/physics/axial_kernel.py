"""Compiled kernel of the ring's axial motion in its groove (:func:`ringfmu.physics.
ring_axial.advance`): adaptive SDIRK2 substeps of the squeeze-damped free motion with
the landing on a flank (seed 002 Eq. 4-5).  The scheme and the landing logic are
documented with ``ring_axial.advance``; this is the same arithmetic on scalars, without
the per-call cost of Python (some two thousand stage evaluations per ring and step).
"""
from __future__ import annotations

import math

from numba import njit

from .stiff import GAMMA

LOWER, FREE, UPPER = -1, 0, 1
_JIT = dict(cache=True, nogil=True)


@njit(**_JIT)
def squeeze_coefficient(x, v, lo, hi, roughness, oil, viscosity, wetted, width):
    """Damping of the flank film the ring approaches; a separating film cavitates
    (half-Sommerfeld condition) and pulls on the ring with nothing."""
    gap = hi - x if v > 0.0 else x - lo
    if gap > oil:
        return 0.0
    return viscosity * (wetted * width) ** 3 / (gap + roughness) ** 3


@njit(**_JIT)
def _f(xx, vv, accel, m, lo, hi, roughness, oil, viscosity, wetted, width):
    c = 0.0
    if viscosity != 0.0:
        c = squeeze_coefficient(min(max(xx, lo), hi), vv, lo, hi, roughness, oil, viscosity,
                                wetted, width)
    return accel - c * vv / m


@njit(**_JIT)
def _stage(bx, bv, h, accel, m, lo, hi, ring):
    """Solve (X, V) = (bx, bv) + h gamma f(X, V) by Newton with a finite-difference Jacobian."""
    roughness, oil, viscosity, wetted, width, clearance = ring
    X, V = bx, bv
    for _ in range(20):
        fv = _f(X, V, accel, m, lo, hi, roughness, oil, viscosity, wetted, width)
        r1, r2 = X - bx - h * GAMMA * V, V - bv - h * GAMMA * fv
        dx = 1e-9 * max(clearance, abs(X))
        dfv_dx = (_f(X + dx, V, accel, m, lo, hi, roughness, oil, viscosity, wetted, width) - fv) / dx
        dv = 1e-6 + 1e-6 * abs(V)
        dfv_dv = (_f(X, V + dv, accel, m, lo, hi, roughness, oil, viscosity, wetted, width) - fv) / dv
        a11, a12 = 1.0, -h * GAMMA
        a21, a22 = -h * GAMMA * dfv_dx, 1.0 - h * GAMMA * dfv_dv
        det = a11 * a22 - a12 * a21
        ddx = (-r1 * a22 + r2 * a12) / det
        ddv = (-r2 * a11 + r1 * a21) / det
        X, V = X + ddx, V + ddv
        if abs(ddx) < 1e-15 + 1e-12 * clearance and abs(ddv) < 1e-12 * (1.0 + abs(V)):
            break
    return V, _f(X, V, accel, m, lo, hi, roughness, oil, viscosity, wetted, width)


@njit(**_JIT)
def sdirk2(x, v, h, accel, m, lo, hi, ring):
    """One SDIRK2 step of x' = v, v' = accel - c(x) v / m'; returns x, v, error norm."""
    clearance = ring[5]
    k1x, k1v = _stage(x, v, h, accel, m, lo, hi, ring)
    k2x, k2v = _stage(x + h * (1.0 - GAMMA) * k1x, v + h * (1.0 - GAMMA) * k1v, h, accel, m,
                      lo, hi, ring)
    x_new = x + h * ((1.0 - GAMMA) * k1x + GAMMA * k2x)
    v_new = v + h * ((1.0 - GAMMA) * k1v + GAMMA * k2v)
    ex = h * (1.0 - GAMMA) * (k1x - k2x)
    ev = h * (1.0 - GAMMA) * (k1v - k2v)
    err = max(abs(ex) / (1e-10 + 1e-6 * clearance), abs(ev) / (1e-6 + 1e-6 * abs(v_new)))
    return x_new, v_new, err


@njit(**_JIT)
def advance(x, v, seat, H, F_down, m, lo, hi, ring):
    """Axial motion over H [s] under the constant force F_down (+ toward the crankcase)
    from (x, v, seat) in the lift range [lo, hi]; ``ring`` = (flank roughness, flank oil,
    flank viscosity, wetted share, width, clearance).  Returns x, v, seat and False when
    the substep limit was reached."""
    clearance = ring[5]
    # a flank is reached when the gap to it is down to the flank roughness: asperities touch
    sigma = min(ring[0], 0.25 * (hi - lo))
    land_lo, land_hi = lo + sigma, hi - sigma
    t, h = 0.0, H
    for _ in range(10000):
        if t >= H * (1.0 - 1e-12):
            return x, v, seat, True
        if (seat == LOWER and F_down >= 0.0) or (seat == UPPER and F_down <= 0.0):
            return (lo if seat == LOWER else hi), 0.0, seat, True  # held: the reaction keeps its sign
        if seat == FREE and ((x <= land_lo and v <= 0.0) or (x >= land_hi and v >= 0.0)):
            seat = LOWER if x <= land_lo else UPPER  # inelastic landing
            x, v = (lo if seat == LOWER else hi), 0.0
            continue
        if seat != FREE:  # leaving a flank: start from it
            x, v, seat = (lo if seat == LOWER else hi), 0.0, FREE
        h = min(h, H - t)
        x1, v1, err = sdirk2(x, v, h, -F_down / m, m, lo, hi, ring)
        if err > 1.0:
            h *= max(0.2, 0.9 / math.sqrt(err))
            continue
        target, has_target = 0.0, False
        if x1 < land_lo and x >= land_lo:
            target, has_target = land_lo, True
        elif x1 > land_hi and x <= land_hi:
            target, has_target = land_hi, True
        if has_target and abs(x1 - target) > 1e-12 + 1e-9 * clearance and h > 1e-15 * H:
            h *= max(min((target - x) / (x1 - x), 0.999), 1e-3)  # secant onto the contact
            continue
        x, v, t = x1, v1, t + h
        if has_target:  # on the contact level: land at the next check
            v = min(v, 0.0) if target == land_lo else max(v, 0.0)
            h = H
            continue
        h *= min(4.0, 0.9 / math.sqrt(max(err, 1e-10)))
    return x, v, seat, False
