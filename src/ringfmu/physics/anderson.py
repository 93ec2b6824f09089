"""Anderson mixing of fixed-point iterates (Walker & Ni, SIAM J. Numer. Anal. 49 (2011)
1715): the periodic states of the slow oil units are fixed points of their exact cycle
maps, reached in far fewer cycles than by repeating the cycle."""
from __future__ import annotations

import numpy as np


def mix(xs, gs):
    """The combination of the last maps ``gs`` = g(``xs``) whose residuals f = g - x
    cancel best in least squares (None with fewer than two)."""
    if len(xs) < 2:
        return None
    F = np.array([g - x for x, g in zip(xs, gs)]).T
    G = np.array(gs).T
    dF, dG = np.diff(F, axis=1), np.diff(G, axis=1)
    gamma, *_ = np.linalg.lstsq(dF, F[:, -1], rcond=None)
    return G[:, -1] - dG @ gamma
