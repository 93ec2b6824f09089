"""Pressure-driven gas flow on a piston land, away from the ring gaps (seed 000 §3.3).

Away from the gaps the land's gas moves as a fully developed channel flow around the
circumference, seed 000 Eq. 6,

    U = -(dp/dx) f_z / mu,

with the resistance coefficient f_z from a Poisson equation on the land's cross-section
(axial y by radial r), laplace(w) = -1 with w = 0 on the walls (liner, piston land,
ring flanks): f_z is the mean of w, and the axial distribution of the flow is
g(y) = int w dr / int int w dr dy.  The gradient dp/dx follows from linearized mass
conservation around the circumference: point sources and sinks at the ring gaps and a
uniform distributed sink (flank flows, storage) set dQ/dx, and a periodic pressure
fixes the constant (the integral of dp/dx around the land is zero).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla


@dataclass(frozen=True)
class CrossSection:
    """Flow cross-section of a land: clearance plus 45-degree chamfers at both grooves.

    Parameters
    ----------
    height : float
        Axial land height L between the two ring flanks [m].
    clearance : float
        Radial piston-to-liner clearance c [m].
    chamfer_top, chamfer_bottom : float
        Legs of the 45-degree chamfers at the upper and lower groove edges [m].
    """

    height: float
    clearance: float
    chamfer_top: float = 0.0
    chamfer_bottom: float = 0.0

    def depth(self, y):
        """Radial depth of the gas channel at axial position y (0 = upper flank) [m]."""
        y = np.asarray(y, dtype=float)
        return (self.clearance + np.maximum(self.chamfer_top - y, 0.0)
                + np.maximum(self.chamfer_bottom - (self.height - y), 0.0))

    def area(self) -> float:
        """Cross-section area [m^2]."""
        L, ct, cb = self.height, self.chamfer_top, self.chamfer_bottom
        return L * self.clearance + 0.5 * (min(ct, L) ** 2 + min(cb, L) ** 2)


@dataclass(frozen=True)
class Resistance:
    """Fully developed flow of a cross-section.

    f_z [m^2]: mean velocity is -(dp/dx) f_z / mu (seed 000 Eq. 6);
    y [m] and g [1/m]: the axial distribution of the flow per unit height (int g dy = 1).
    """

    f_z: float
    y: np.ndarray
    g: np.ndarray


def resistance(section: CrossSection, n_axial: int = 96, n_clearance: int = 12) -> Resistance:
    """Solve laplace(w) = -1 on the cross-section, w = 0 on its walls (seed 000 Eq. 6).

    Five-point finite differences on a rectangular grid (n_axial cells over the height,
    n_clearance over the clearance), the staircase of the chamfers resolved cell by cell.

    Parameters
    ----------
    section : CrossSection
        Land cross-section.
    n_axial, n_clearance : int
        Cells over the land height and over the radial clearance [-].

    Returns
    -------
    Resistance
        f_z [m^2] and the axial flow distribution g(y) [1/m] at the cell centres.
    """
    L = section.height
    dy, dr = L / n_axial, section.clearance / n_clearance
    y = (np.arange(n_axial) + 0.5) * dy
    depth = section.depth(y)
    n_r = int(np.ceil(depth.max() / dr))
    r = (np.arange(n_r) + 0.5) * dr
    inside = r[None, :] < depth[:, None]
    idx = -np.ones(inside.shape, dtype=int)
    idx[inside] = np.arange(inside.sum())
    rows, cols, vals = [], [], []
    for (j, k), n in np.ndenumerate(idx):
        if n < 0:
            continue
        diag = 0.0
        for dj, dk in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            jj, kk = j + dj, k + dk
            coef = 1.0 / (dy * dy) if dj else 1.0 / (dr * dr)
            if 0 <= jj < n_axial and 0 <= kk < n_r and idx[jj, kk] >= 0:
                rows.append(n), cols.append(idx[jj, kk]), vals.append(-coef)
                diag += coef
            else:  # wall half a cell away: w = 0 there (ghost value -w)
                diag += 2.0 * coef
        rows.append(n), cols.append(n), vals.append(diag)
    A = sp.csc_matrix((vals, (rows, cols)), shape=(idx.max() + 1,) * 2)
    field = np.zeros(inside.shape)
    field[inside] = spla.spsolve(A, np.ones(A.shape[0]))
    per_height = field.sum(axis=1) * dr  # int w dr [m^3]
    total = per_height.sum() * dy
    return Resistance(f_z=total / (inside.sum() * dy * dr), y=y, g=per_height / total)


def circumferential_flow(x, circumference, point_positions, point_flows, distributed=0.0):
    """Volume flow around a land with periodic pressure (linearized mass conservation).

    dQ/dx = sum_k q_k delta(x - x_k) - distributed / C, with the constant chosen so that
    the pressure drop around the land vanishes (int Q dx = 0 for a uniform resistance).

    Parameters
    ----------
    x : ndarray
        Circumferential positions where Q is wanted, in [0, C) [m].
    circumference : float
        Land circumference C [m].
    point_positions : sequence of float
        Positions of the point sources (gaps) [m].
    point_flows : sequence of float
        Volume flows into the land at those points (negative = sink) [m^3/s].
    distributed : float
        Net volume flow leaving the land uniformly along the circumference [m^3/s].

    Returns
    -------
    Q : ndarray
        Circumferential volume flow, positive toward increasing x [m^3/s].
    """
    C = circumference
    x = np.mod(np.asarray(x, dtype=float), C)
    Q = -distributed * x / C
    const = distributed / 2.0  # makes the distributed part's mean zero
    for xk, qk in zip(point_positions, point_flows):
        xk = float(np.mod(xk, C))
        Q = Q + qk * (x >= xk)
        const -= qk * (C - xk) / C
    return Q + const
