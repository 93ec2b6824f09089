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
# parameter vector of one contact
(_W, _CURV, _OFF, _TAPER, _LOAD, _U, _MU, _PT, _PB, _HIN, _SIG, _ASP, _HPREV, _DT, _SQ, _ALPHA,
 _NF, _NA) = range(18)
# after them: the last residual's log h0, its two loads and film (reused for the root)
_LAST, _LAST_WH, _LAST_WA, _LAST_FILM = 18, 19, 20, 21
_SIZE = _LAST_FILM + 9


@njit(**_JIT)
def _parts(h0, P):
    """(hydrodynamic load, asperity load, film) at h0; film None-like (first entry -1)
    without sliding or squeeze, else sliding_film's tuple preceded by 0."""
    hdot = (h0 - P[_HPREV]) / P[_DT] if P[_SQ] != 0.0 else 0.0
    W_a = asperity_load(P[_W], P[_CURV], P[_OFF], P[_TAPER], h0, P[_SIG], P[_ASP], int(P[_NA]))
    if P[_U] == 0.0 and hdot == 0.0:
        return 0.0, W_a, (-1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    r = sliding_film(P[_W], P[_CURV], P[_OFF], P[_TAPER], h0, P[_U], P[_MU], P[_PT], P[_PB],
                     P[_HIN], hdot, P[_SIG], P[_ALPHA], int(P[_NF]))
    return r[3], W_a, (0.0, r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7])


@njit(**_JIT)
def _residual(log_h, P):
    """Film plus asperity load minus the face load [N/m]; the parts are kept in P."""
    W_h, W_a, film = _parts(math.exp(log_h), P)
    P[_LAST], P[_LAST_WH], P[_LAST_WA] = log_h, W_h, W_a
    for k in range(9):
        P[_LAST_FILM + k] = film[k]
    return W_h + W_a - P[_LOAD]


_root = _brent_for(_residual)


@njit(**_JIT)
def contact(P, guess, h_max):
    """Load balance with the parameters P (see the indices above), starting in a narrow
    bracket around ``guess`` (<= 0: none).  Returns (status, h0, W_h, W_a, film); status
    FILM, TOO_THICK or OVERLOAD; film as in :func:`_parts`."""
    nothing = (-1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    sigma = P[_SIG]
    lo, hi = math.log(0.05 * sigma), math.log(h_max)
    a = b = fa = fb = 0.0
    found = False
    if 0.05 * sigma < guess < h_max:
        for width in (0.02, 0.3):  # the film changes little over one step: a narrow bracket first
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
    x = _root(a, b, fa, fb, P, 1e-10, 4.0 * np.finfo(np.float64).eps)  # h0 to 1e-10 relative
    h0 = math.exp(x)
    if x == P[_LAST]:  # the root is the last point evaluated: its film is at hand
        f = P[_LAST_FILM:_LAST_FILM + 9]
        return FILM, h0, P[_LAST_WH], P[_LAST_WA], (f[0], f[1], f[2], f[3], f[4], f[5], f[6],
                                                      f[7], f[8])
    W_h, W_a, film = _parts(h0, P)
    return FILM, h0, W_h, W_a, film


def parameters(width, curvature, offset, taper, load, U_down, mu, p_top, p_bottom, h_in, sigma,
               asperity_prefactor, h_prev, dt, squeeze, alpha, n_film, n_asperity):
    """The parameter vector of :func:`contact`."""
    P = np.full(_SIZE, np.nan)
    P[:_LAST] = (width, curvature, offset, taper, load, U_down, mu, p_top, p_bottom, h_in, sigma,
                 asperity_prefactor, h_prev, dt, float(squeeze), alpha, n_film, n_asperity)
    return P
