"""Crankshaft speed: energy balance, the dynamometer's equilibrium, gas torque by virtual work."""
import math

import numpy as np
import pytest

from ringfmu.physics import crankshaft as cs
from ringfmu.physics import kinematics as k

GEOM = k.CrankGeometry(0.0954, 0.1049, 0.173, 0.0006, 17.5)


def test_gas_torque_is_the_virtual_work_of_the_piston_force():
    """T dtheta = F dx: the torque integrated over a stroke is the force times the stroke."""
    omega, p = 200.0, 30e5
    th = np.linspace(0.0, math.pi, 20001)
    v = k.piston_motion(GEOM, th, omega)[1]
    T = np.array([cs.gas_torque(p, 1e5, GEOM.bore, vi, omega) for vi in v])
    x = k.piston_motion(GEOM, np.array([0.0, math.pi]), omega)[0]
    work = np.trapezoid(T, th)
    assert work == pytest.approx((p - 1e5) * math.pi * GEOM.bore**2 / 4 * (x[1] - x[0]), rel=1e-6)


def test_constant_torque_without_dynamometer_gain_ramps_the_speed_linearly():
    omega, J, T = 100.0, 0.5, 40.0
    for _ in range(1000):
        omega = cs.step_speed(omega, 1e-3, J, T, 10.0, 0.0, 150.0)
    assert omega == pytest.approx(100.0 + (T - 10.0) / J * 1.0, rel=1e-12)


def test_the_dynamometer_settles_where_its_torque_balances_the_drive():
    omega = 150.0
    for _ in range(20000):
        omega = cs.step_speed(omega, 1e-3, 0.3, 120.0, 100.0, 50.0, 200.0)
    assert omega == pytest.approx(200.0 + (120.0 - 100.0) / 50.0, rel=1e-12)


def test_friction_needs_a_turning_crank():
    with pytest.raises(ValueError, match="omega = 0"):
        cs.friction_torque(50.0, 0.0)
