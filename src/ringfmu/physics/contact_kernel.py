"""Compiled load balance of a ring face (:func:`ringfmu.physics.ring_liner.contact`):
the minimum film h0 at which film and asperities carry the face load, by Brent's
method on log h0 with the film kernels of :mod:`.film_kernel` inside.  Some ten film
solves per contact, six contacts per step: in Python each cost more in calls than in
arithmetic.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .film_kernel import FILM, _brent_for, asperity_load, sliding_film

TOO_THICK, OVERLOAD = 3, 4  # the load is carried above h_max / exceeds the asperities at 0.05 sigma
_JIT = dict(cache=True, nogil=True)
#: below this sliding speed the squeeze film of the approaching ring is resolved [m/s]
U_SQUEEZE = 1.0
XTOL = 1e-10  # of log h0: h0 to 1e-10 relative
SECANT_START = 1e-3  # first secant step in log h0 (the median change per 0.5 deg step: 4e-3)
SECANT_STEPS = 8
# parameter vector of one contact
(_W, _CURV, _OFF, _TAPER, _LOAD, _U, _MU, _PT, _PB, _HIN, _SIG, _ASP, _HPREV, _DT, _SQ, _ALPHA,
 _NF, _NA) = range(18)
# after them: the last residual's log h0, its two loads and film (reused for the root)
_LAST, _LAST_WH, _LAST_WA, _LAST_FILM = 18, 19, 20, 21
_SIZE = _LAST_FILM + 10


@njit(**_JIT)
def _parts(h0, P):
    """(hydrodynamic load, asperity load, film) at h0; film None-like (first entry -1)
    without sliding or squeeze, else sliding_film's tuple preceded by 0."""
    hdot = (h0 - P[_HPREV]) / P[_DT] if P[_SQ] != 0.0 else 0.0
    W_a = asperity_load(P[_W], P[_CURV], P[_OFF], P[_TAPER], h0, P[_SIG], P[_ASP], int(P[_NA]))
    if P[_U] == 0.0 and hdot == 0.0:
        return 0.0, W_a, (-1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    r = sliding_film(P[_W], P[_CURV], P[_OFF], P[_TAPER], h0, P[_U], P[_MU], P[_PT], P[_PB],
                     P[_HIN], hdot, P[_SIG], P[_ALPHA], int(P[_NF]))
    return r[3], W_a, (0.0, r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8])


@njit(**_JIT)
def _residual(log_h, P):
    """Film plus asperity load minus the face load [N/m]; the parts are kept in P."""
    W_h, W_a, film = _parts(math.exp(log_h), P)
    P[_LAST], P[_LAST_WH], P[_LAST_WA] = log_h, W_h, W_a
    for k in range(10):
        P[_LAST_FILM + k] = film[k]
    return W_h + W_a - P[_LOAD]


_root = _brent_for(_residual)


@njit(**_JIT)
def contact(P, guess, h_max):
    """Load balance with the parameters P (see the indices above), starting in a narrow
    bracket around ``guess`` (<= 0: none).  Returns (status, h0, W_h, W_a, film); status
    FILM, TOO_THICK or OVERLOAD; film as in :func:`_parts`."""
    nothing = (-1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    sigma = P[_SIG]
    lo, hi = math.log(0.05 * sigma), math.log(h_max)
    a = b = fa = fb = 0.0
    found = False
    if 0.05 * sigma < guess < h_max:
        # the film changes little over one step: secant steps from the last root, which
        # converge superlinearly (some five film solves) where Brent must also close its
        # bracket on the far side; any doubt (a flat or jumping residual) goes to Brent
        x = _secant(math.log(guess), lo, hi, P)
        if x == x:  # not NaN: converged; the root is the last point evaluated
            return _at_last(x, P)
        for width in (0.02, 0.3):  # a narrow bracket first
            a, b = max(math.log(guess) - width, lo), min(math.log(guess) + width, hi)
            fa, fb = _residual(a, P), _residual(b, P)
            if fa > 0.0 > fb:
                found = True
                break
    if not found:
        fb = _residual(hi, P)
        if fb > 0.0:
            return TOO_THICK, 0.0, 0.0, 0.0, nothing
        fa = _residual(lo, P)
        if fa < 0.0:
            return OVERLOAD, 0.0, 0.0, 0.0, nothing
        a, b = lo, hi
    x = _root(a, b, fa, fb, P, XTOL, 4.0 * np.finfo(np.float64).eps)  # h0 to 1e-10 relative
    if x == P[_LAST]:  # the root is the last point evaluated: its film is at hand
        return _at_last(x, P)
    h0 = math.exp(x)
    W_h, W_a, film = _parts(h0, P)
    return FILM, h0, W_h, W_a, film


@njit(**_JIT)
def _at_last(x, P):
    f = P[_LAST_FILM:_LAST_FILM + 10]
    return FILM, math.exp(x), P[_LAST_WH], P[_LAST_WA], (f[0], f[1], f[2], f[3], f[4], f[5], f[6],
                                                          f[7], f[8], f[9])


@njit(**_JIT)
def _secant(x0, lo, hi, P):
    """Root of the residual by secant steps from x0 (log h0), staying within 0.3 of it,
    where the residual falls (as Brent's bracket, carried load above the load below the
    root): the last point evaluated once a step falls below XTOL (its error: the root
    is much closer to the next point), else NaN."""
    start = x0
    f0 = _residual(x0, P)
    # the carried load falls as the film thickens: step toward the root
    x1 = min(max(x0 + (SECANT_START if f0 > 0.0 else -SECANT_START), lo), hi)
    f1 = _residual(x1, P)
    for _ in range(SECANT_STEPS):
        if f1 == f0:
            break
        x2 = x1 - f1 * (x1 - x0) / (f1 - f0)
        if not (lo <= x2 <= hi) or abs(x2 - start) > 0.3:
            break
        if abs(x2 - x1) < XTOL:
            return x1 if (f1 - f0) / (x1 - x0) < 0.0 else math.nan
        x0, f0 = x1, f1
        x1, f1 = x2, _residual(x2, P)
    return math.nan


@njit(**_JIT)
def carried(P, h0):
    """(W_h, W_a, film) at the minimum film h0 with the parameters P (its load unused):
    what :func:`contact` balances against the load, film as in :func:`_parts`."""
    return _parts(h0, P)


def parameters(width, curvature, offset, taper, load, U_down, mu, p_top, p_bottom, h_in, sigma,
               asperity_prefactor, h_prev, dt, squeeze, alpha, n_film, n_asperity):
    """The parameter vector of :func:`contact`."""
    P = np.full(_SIZE, np.nan)
    P[:_LAST] = (width, curvature, offset, taper, load, U_down, mu, p_top, p_bottom, h_in, sigma,
                 asperity_prefactor, h_prev, dt, float(squeeze), alpha, n_film, n_asperity)
    return P
