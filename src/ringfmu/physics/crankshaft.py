"""Crankshaft speed of one cylinder on a speed-controlled dynamometer: the engine system
around the ring pack (issue 10), so that the ring friction acts back on the engine.

    J d(omega)/dt = T_gas - T_fric - T_load,
    T_gas  = (p_cyl - p_case) A_p dx_p/dtheta,  dx_p/dtheta = v_p / omega   (virtual work
             of the gas force on the piston, x_p positive toward the crankcase),
    T_fric = sum(P_fric) / omega                 (ring-pack friction power as a torque),
    T_load = T_0 + K (omega - omega_ref)         (dynamometer in speed control).

The load term is integrated implicitly, so any gain is stable at any step.
"""
from __future__ import annotations

import math


def gas_torque(p_cyl, p_case, bore, v_p, omega):
    """Torque of the gas force on the piston about the crank [N m]."""
    if not omega > 0.0:
        raise ValueError(f"omega = {omega:g} rad/s: the gas torque needs a turning crank (omega > 0)")
    return (p_cyl - p_case) * math.pi * bore**2 / 4.0 * v_p / omega


def friction_torque(power, omega):
    """Resisting torque of a friction power [N m]."""
    if not omega > 0.0:
        raise ValueError(f"omega = {omega:g} rad/s: friction power needs a turning crank (omega > 0)")
    return power / omega


def step_speed(omega, h, inertia, torque, T0, gain, omega_ref):
    """omega after a step h [s] under the driving torque ``torque`` [N m] (gas minus
    friction) against the dynamometer (implicit in its speed-proportional part)."""
    return (omega + h / inertia * (torque - T0 + gain * omega_ref)) / (1.0 + h * gain / inertia)
