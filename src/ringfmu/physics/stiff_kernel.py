"""Compiled form of :func:`.stiff.integrate` for a compiled right-hand side: the same
SDIRK2 stages, simplified Newton iterations, finite-difference Jacobian, rejections and
step control.  A step of the gas network takes some hundred evaluations of its six
vessels; called from Python each cost more in calls than in arithmetic.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .stiff import B, GAMMA

_JIT = dict(cache=True, nogil=True, error_model="numpy")
OK, TOO_MANY = 0, 1


@njit(**_JIT)
def _lu(M):
    """LU factors of M with partial pivoting, in place: (LU, pivots)."""
    n = M.shape[0]
    piv = np.arange(n)
    for k in range(n):
        p = k + np.argmax(np.abs(M[k:, k]))
        if p != k:
            for j in range(n):
                M[k, j], M[p, j] = M[p, j], M[k, j]
            piv[k], piv[p] = piv[p], piv[k]
        if M[k, k] != 0.0:
            for i in range(k + 1, n):
                M[i, k] /= M[k, k]
                for j in range(k + 1, n):
                    M[i, j] -= M[i, k] * M[k, j]
    return M, piv


@njit(**_JIT)
def _solve(LU, piv, b):
    n = b.shape[0]
    x = b[piv].copy()
    for i in range(n):
        for j in range(i):
            x[i] -= LU[i, j] * x[j]
    for i in range(n - 1, -1, -1):
        for j in range(i + 1, n):
            x[i] -= LU[i, j] * x[j]
        x[i] /= LU[i, i]
    return x


def sdirk_for(rhs):
    """``integrate(y0, H, h0, atol, rtol, max_substeps, args) -> (status, y, q, h)`` for
    the compiled ``rhs(y, s, args) -> (dydt, q)``; status OK or TOO_MANY (substeps).
    Call it from a compiled module-level function (see ``gas_kernel.integrate_masses``)."""

    def integrate(y0, H, h0, atol, rtol, max_substeps, args):
        n = y0.shape[0]
        y = y0.copy()
        q = rhs(y, 1.0, args)[1] * 0.0
        t = 0.0
        h = min(h0 if h0 > 0.0 else H, H)
        for _ in range(max_substeps):
            if t >= H * (1.0 - 1e-12):
                return OK, y, q, h
            h = min(h, H - t)
            # one substep (stiff._substep): accepted with its error norm, or retried
            s0, ds = t / H, h / H
            f0, q0 = rhs(y, s0, args)
            M = np.eye(n)
            for k in range(n):
                dy = 1e-7 * max(abs(y[k]), atol[k])
                yk = y.copy()
                yk[k] += dy
                fk = rhs(yk, s0, args)[0]
                for i in range(n):
                    M[i, k] -= h * GAMMA * ((fk[i] - f0[i]) / dy)
            LU, piv = _lu(M)
            ks = np.empty((2, n))
            qs = np.empty((2, q0.shape[0]))
            base, guess = y, f0
            failed = False
            for stage in range(2):
                s = s0 + (GAMMA if stage == 0 else 1.0) * ds
                Y = base + h * GAMMA * guess
                converged = False
                for _ in range(8):
                    G = Y - base - h * GAMMA * rhs(Y, s, args)[0]
                    if not np.all(np.isfinite(G)):
                        break
                    dY = _solve(LU, piv, -G)
                    Y = Y + dY
                    if np.all(np.abs(dY) <= 1e-3 * (atol + rtol * np.abs(Y))):
                        converged = True
                        break
                if not converged or np.any(Y < 0.0):
                    failed = True
                    break
                k_, qk = rhs(Y, s, args)
                ks[stage], qs[stage] = k_, qk
                base, guess = y + h * (1.0 - GAMMA) * k_, k_
            if not failed:
                y_new = y + h * (B[0] * ks[0] + B[1] * ks[1])
                failed = np.any(y_new < 0.0)
            if failed:
                h *= 0.25
                continue
            err = np.max(np.abs(h * (1.0 - GAMMA) * (ks[0] - ks[1])) / (atol + rtol * np.abs(y_new)))
            if err <= 1.0:
                y, t = y_new, t + h
                q = q + h * (B[0] * qs[0] + B[1] * qs[1])
            h *= min(4.0, max(0.2, 0.9 / math.sqrt(max(err, 1e-10))))
        return TOO_MANY, y, q, h

    # numba's disk cache keys on the qualified name: one per rhs
    origin = rhs.py_func
    integrate.__name__ = integrate.__qualname__ = (
        f"sdirk_integrate_of_{origin.__module__.rsplit('.', 1)[-1]}{origin.__name__}")
    return njit(**_JIT)(integrate)
