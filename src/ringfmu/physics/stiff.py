"""Adaptive L-stable integrator for small stiff systems within one communication step.

Two-stage SDIRK of Alexander (1977), gamma = 1 - 1/sqrt(2): second order, L-stable,
stiffly accurate; the embedded first-order solution uses b = (0, 1), so the local
error estimate is h (1 - gamma) (k1 - k2).  Stage equations are solved by simplified
Newton iterations with a finite-difference Jacobian taken once per substep.

The update is written as y + h sum(b_i k_i) with the k_i evaluated at the converged
stages, and quadrature outputs (e.g. cumulated boundary flows) use the same k_i: any
linear invariant of the system (a mass balance) is therefore kept to rounding error.
"""
from __future__ import annotations

import numpy as np

GAMMA = 1.0 - 1.0 / np.sqrt(2.0)
B = (1.0 - GAMMA, GAMMA)


def integrate(rhs, y0, H, h0, atol, rtol=1e-6, max_substeps=20000):
    """Integrate dy/dt = rhs(y, s) over one step of length H.

    Parameters
    ----------
    rhs : callable
        ``rhs(y, s) -> (dydt, q)`` with s in [0, 1] the fraction of the step, and q a
        vector of quadrature integrands (integrated alongside, not fed back).
    y0 : ndarray
        State at the start of the step; must stay non-negative (masses).
    H : float
        Step length [s].
    h0 : float
        First substep to try [s] (the last accepted one of the previous step).
    atol : ndarray
        Absolute tolerance per state.
    rtol : float
        Relative tolerance.

    Returns
    -------
    y : ndarray
        State at the end of the step.
    q : ndarray
        Integral of the quadrature integrands over the step.
    h : float
        Last accepted substep [s].
    """
    y = np.array(y0, dtype=float)
    q = None
    t, h = 0.0, min(h0 or H, H)
    for _ in range(max_substeps):
        if t >= H * (1.0 - 1e-12):
            return y, (q if q is not None else rhs(y, 1.0)[1] * 0.0), h
        h = min(h, H - t)
        res = _substep(rhs, y, t / H, h / H, h, atol, rtol)
        if res is None:
            h *= 0.25
            continue
        y_new, dq, err = res
        if err <= 1.0:
            y, t = y_new, t + h
            q = dq if q is None else q + dq
        h *= min(4.0, max(0.2, 0.9 / np.sqrt(max(err, 1e-10))))
    raise RuntimeError(f"stiff integrator: more than {max_substeps} substeps in one step")


def _substep(rhs, y0, s0, ds, h, atol, rtol):
    """One SDIRK2 substep: (y, quadrature, error norm), or None when it must be retried."""
    n = len(y0)
    f0, _ = rhs(y0, s0)
    J = np.empty((n, n))
    for k in range(n):
        dy = 1e-7 * max(abs(y0[k]), atol[k])
        yk = y0.copy()
        yk[k] += dy
        J[:, k] = (rhs(yk, s0)[0] - f0) / dy
    M = np.eye(n) - h * GAMMA * J
    ks, qs = [], []
    base, guess = y0, f0
    for c in (GAMMA, 1.0):
        Y = base + h * GAMMA * guess
        s = s0 + c * ds
        for _ in range(8):
            G = Y - base - h * GAMMA * rhs(Y, s)[0]
            if not np.all(np.isfinite(G)):
                return None
            dY = np.linalg.solve(M, -G)
            Y = Y + dY
            if np.all(np.abs(dY) <= 1e-3 * (atol + rtol * np.abs(Y))):
                break
        else:
            return None
        if np.any(Y < 0.0):
            return None
        k, qk = rhs(Y, s)
        ks.append(k)
        qs.append(qk)
        base, guess = y0 + h * (1.0 - GAMMA) * k, k
    y = y0 + h * (B[0] * ks[0] + B[1] * ks[1])
    if np.any(y < 0.0):
        return None
    err = h * (1.0 - GAMMA) * (ks[0] - ks[1])
    return y, h * (B[0] * qs[0] + B[1] * qs[1]), float(np.max(np.abs(err) / (atol + rtol * np.abs(y))))
