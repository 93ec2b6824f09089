"""Periodic interpolation of one engine cycle against crank angle.

scipy's periodic CubicSpline gives the coefficients; evaluation at a single angle is
done here in plain Python because a communication step asks for one value at a time
and a scipy call costs several microseconds.
"""
from __future__ import annotations

from bisect import bisect_right

import numpy as np
from scipy.interpolate import CubicSpline

CYCLE_DEG = 720.0


class PeriodicCubic:
    """C2-continuous periodic interpolant of samples over one 720 deg cycle.

    Parameters
    ----------
    theta : ndarray
        Strictly increasing crank angles within [0, 720) [deg].
    values : ndarray
        Samples at ``theta`` (any unit).
    """

    def __init__(self, theta, values):
        theta = np.asarray(theta, dtype=float)
        values = np.asarray(values, dtype=float)
        knots = np.append(theta, theta[0] + CYCLE_DEG)
        spline = CubicSpline(knots, np.append(values, values[0]), bc_type="periodic")
        self._x = knots.tolist()
        self._c = spline.c.T.tolist()  # per interval: [c3, c2, c1, c0]
        self._x0 = float(knots[0])
        self.spline = spline

    def __call__(self, theta: float) -> float:
        """Value at one crank angle [deg] (any real number, wrapped into the cycle)."""
        t = self._x0 + (theta - self._x0) % CYCLE_DEG
        i = min(bisect_right(self._x, t) - 1, len(self._c) - 1)
        dx = t - self._x[i]
        c3, c2, c1, c0 = self._c[i]
        return ((c3 * dx + c2) * dx + c1) * dx + c0

    def evaluate(self, theta):
        """Vectorised value at crank angles [deg]."""
        theta = np.asarray(theta, dtype=float)
        return self.spline(self._x0 + (theta - self._x0) % CYCLE_DEG)


class PeriodicLinear:
    """Piecewise-linear periodic interpolant on a uniform grid starting at 0 deg.

    Used for quantities with jumps at valve events (Woschni's gas velocity), where a
    cubic would ring.

    Parameters
    ----------
    values : ndarray
        Samples at ``k * 720 / len(values)`` deg, k = 0 .. n-1.
    """

    def __init__(self, values):
        self._v = np.asarray(values, dtype=float).tolist()
        self._n = len(self._v)
        self._d = CYCLE_DEG / self._n

    def __call__(self, theta: float) -> float:
        """Value at one crank angle [deg]."""
        u = (theta % CYCLE_DEG) / self._d
        i = int(u)
        f = u - i
        i %= self._n
        return self._v[i] * (1.0 - f) + self._v[(i + 1) % self._n] * f
