"""Slider-crank kinematics with piston-pin offset, exact (no series expansion).

Source: seed 003 (CFD + math models for a diesel ring pack), Eq. 1-3.

Geometry: crank radius ``l_c`` (= stroke / 2), connecting rod ``l_r``, pin offset
``d``.  The crank angle ``phi`` is measured from the cylinder axis through the crank
centre; with an offset the true dead centres are shifted away from phi = 0 / 180 deg.
The rod angle follows seed 003 Eq. 3, ``beta = asin(-(l_c sin(phi) + d) / l_r)``, and
the pin height above the crank centre is ``y = l_c cos(phi) + l_r cos(beta)``.

Sign conventions (DESIGN.md): ``x_p`` is the distance of the piston below its TDC
position (>= 0); ``v_p`` and ``a_p`` are its time derivatives, positive toward the
crankcase, i.e. ``v_p = -dy/dt``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class CrankGeometry:
    """Slider-crank geometry.

    Parameters
    ----------
    bore : float
        Cylinder bore [m].
    stroke : float
        Nominal stroke, twice the crank radius [m].
    rod_length : float
        Connecting-rod length, pin centre to crank-pin centre [m].
    pin_offset : float
        Piston-pin offset ``d`` of seed 003 Eq. 3 [m].
    compression_ratio : float
        Geometric compression ratio, V_BDC / V_TDC over the true dead centres [-].
    """

    bore: float
    stroke: float
    rod_length: float
    pin_offset: float = 0.0
    compression_ratio: float = 17.0

    @property
    def crank_radius(self) -> float:
        """Crank radius l_c [m]."""
        return 0.5 * self.stroke

    @property
    def piston_area(self) -> float:
        """Piston crown area projected on the bore [m^2]."""
        return 0.25 * np.pi * self.bore**2

    @property
    def y_tdc(self) -> float:
        """Pin height above the crank centre at the true TDC (rod and crank aligned) [m]."""
        return float(np.sqrt((self.rod_length + self.crank_radius) ** 2 - self.pin_offset**2))

    @property
    def y_bdc(self) -> float:
        """Pin height above the crank centre at the true BDC [m]."""
        return float(np.sqrt((self.rod_length - self.crank_radius) ** 2 - self.pin_offset**2))

    @property
    def true_stroke(self) -> float:
        """Piston travel between the true dead centres; > stroke when d != 0 [m]."""
        return self.y_tdc - self.y_bdc

    @property
    def swept_volume(self) -> float:
        """Swept volume over the true stroke [m^3]."""
        return self.piston_area * self.true_stroke

    @property
    def clearance_volume(self) -> float:
        """Cylinder volume at the true TDC [m^3]."""
        return self.swept_volume / (self.compression_ratio - 1.0)

    @property
    def phi_tdc(self) -> float:
        """Crank angle of the true TDC, measured from the cylinder axis [rad]."""
        return float(np.arcsin(-self.pin_offset / (self.rod_length + self.crank_radius)))

    @property
    def phi_bdc(self) -> float:
        """Crank angle of the true BDC, measured from the cylinder axis [rad]."""
        return float(np.pi - np.arcsin(self.pin_offset / (self.rod_length - self.crank_radius)))


def rod_angle(geom: CrankGeometry, phi):
    """Rod angle to the cylinder axis, seed 003 Eq. 3.

    Parameters
    ----------
    geom : CrankGeometry
        Slider-crank geometry.
    phi : float or ndarray
        Crank angle from the cylinder axis [rad].

    Returns
    -------
    beta : float or ndarray
        Rod angle [rad].
    """
    return np.arcsin(-(geom.crank_radius * np.sin(phi) + geom.pin_offset) / geom.rod_length)


def piston_motion(geom: CrankGeometry, phi, omega):
    """Exact piston position, velocity and acceleration (seed 003 Eq. 1-3).

    The 2x2 systems of Eq. 1 (velocities) and Eq. 2 (accelerations, constant crank
    speed) are solved in closed form: their second rows give the rod's relative
    angular velocity and acceleration, their first rows the piston's.

    Parameters
    ----------
    geom : CrankGeometry
        Slider-crank geometry.
    phi : float or ndarray
        Crank angle from the cylinder axis [rad].
    omega : float or ndarray
        Crank angular speed [rad/s].

    Returns
    -------
    x_p : float or ndarray
        Piston distance below its TDC position [m].
    v_p : float or ndarray
        Piston velocity, positive toward the crankcase [m/s].
    a_p : float or ndarray
        Piston acceleration, positive toward the crankcase [m/s^2].
    beta : float or ndarray
        Rod angle [rad].
    """
    lc, lr = geom.crank_radius, geom.rod_length
    beta = rod_angle(geom, phi)
    s, c = np.sin(phi), np.cos(phi)
    sb, cb = np.sin(beta), np.cos(beta)
    # Eq. 1, second row: -lc w cos(phi) = lr cos(beta) w_rel
    w_rel = -lc * omega * c / (lr * cb)
    # Eq. 1, first row: -lc w sin(phi) = lr sin(beta) w_rel + v_up
    v_up = -lc * omega * s - lr * sb * w_rel
    # Eq. 2, second row: lr cos(beta) a_rel = lc w^2 sin(phi) + lr w_rel^2 sin(beta)
    a_rel = (lc * omega**2 * s + lr * w_rel**2 * sb) / (lr * cb)
    # Eq. 2, first row: lr sin(beta) a_rel + a_up = -lc w^2 cos(phi) - lr w_rel^2 cos(beta)
    a_up = -lc * omega**2 * c - lr * w_rel**2 * cb - lr * sb * a_rel
    y = lc * c + lr * cb
    return geom.y_tdc - y, -v_up, -a_up, beta


def cylinder_volume(geom: CrankGeometry, x_p):
    """Cylinder volume above the piston.

    Parameters
    ----------
    geom : CrankGeometry
        Slider-crank geometry.
    x_p : float or ndarray
        Piston distance below TDC [m].

    Returns
    -------
    volume : float or ndarray
        Cylinder volume [m^3].
    """
    return geom.clearance_volume + geom.piston_area * x_p


def check_geometry(geom: CrankGeometry) -> list[str]:
    """Problems that make the geometry non-physical, each naming the variable.

    Parameters
    ----------
    geom : CrankGeometry
        Slider-crank geometry.

    Returns
    -------
    problems : list of str
        Empty when the mechanism can rotate through a full revolution.
    """
    problems = []
    lc = geom.crank_radius
    if not geom.rod_length > lc + abs(geom.pin_offset):
        problems.append(
            f"rod_length = {geom.rod_length:g} m must exceed crank radius + |pin_offset| = "
            f"{lc + abs(geom.pin_offset):g} m (valid range: rod_length > stroke/2 + |pin_offset|)"
        )
    return problems
