"""Crankshaft unit: the engine speed from the gas torque, the ring-pack friction and a
speed-controlled dynamometer (physics: :mod:`ringfmu.physics.crankshaft`).

Defaults: one cylinder of the Isuzu 4JJ1 (seed 003): a quarter of a 4-cylinder engine's
rotating inertia (flywheel, crank, damper about 1.2 kg m2 for a 3 L diesel: chosen), a
dynamometer holding 2000 rpm whose base torque is the cylinder's share of 408 N m, with
a gain that lets 1 N m move the speed by 0.05 rpm.
"""
from __future__ import annotations

import math

from ...physics import crankshaft
from ..interface import input_, output, parameter
from ..slave import RingSlave
from .crank_kinematics import BORE

RPM = math.pi / 30.0


class Crankshaft(RingSlave):
    """Crank speed from the cylinder's gas torque, ring friction and the dynamometer."""

    description = ("Crankshaft speed of one cylinder: gas torque from the cylinder pressure, "
                   "ring-pack friction power as a torque, speed-controlled dynamometer")
    default_experiment_times = (0.0, 0.06, 1.0 / 12000.0)
    interface = (
        BORE,
        parameter("inertia", 0.3, "kg.m2", "Rotating inertia of the cylinder's share of the "
                  "engine", min=1e-4, max=1e4),
        parameter("omega_ref", 2000.0 * RPM, "rad/s", "Speed the dynamometer holds",
                  display_unit="rpm", min=1.0, max=2000.0),
        parameter("T_load0", 102.0, "N.m", "Dynamometer torque at omega_ref", min=-1e5, max=1e5),
        parameter("gain", 200.0, "N.m.s/rad", "Dynamometer torque per unit of speed error",
                  min=0.0, max=1e7),
        parameter("p_case", 1e5, "Pa", "Crankcase pressure under the piston", display_unit="bar",
                  min=0.0, max=1e7),
        input_("p_cyl", 1e5, "Pa", "Cylinder pressure", display_unit="bar", min=0.0, max=1e9),
        input_("v_p", 0.0, "m/s", "Piston velocity, + toward the crankcase (CrankKinematics)",
               min=-1e3, max=1e3),
        *(input_(f"P_fric{i}", 0.0, "W", f"Friction power of ring {i}", min=0.0, max=1e7)
          for i in (1, 2, 3)),
        output("omega", "rad/s", "Crank speed", display_unit="rpm"),
        output("T_gas", "N.m", "Gas torque on the crank"),
        output("T_fric", "N.m", "Ring-pack friction torque"),
        output("T_load", "N.m", "Dynamometer torque"),
        output("W_gas", "J", "Work of the gas on the crank since t = 0", display_unit="kJ"),
        output("W_fric", "J", "Ring-pack friction work since t = 0", display_unit="kJ"),
        output("W_load", "J", "Work taken by the dynamometer since t = 0", display_unit="kJ"),
        output("E_kin", "J", "Kinetic energy of the rotating parts", display_unit="kJ"),
    )

    def setup(self):
        self._omega = self.omega_ref
        self._torques = (0.0, 0.0, self.T_load0)
        self._work = [0.0, 0.0, 0.0]

    def step(self, t, h):
        w0 = self._omega
        T_gas = crankshaft.gas_torque(self.p_cyl, self.p_case, self.bore, self.v_p, w0)
        T_fric = crankshaft.friction_torque(self.P_fric1 + self.P_fric2 + self.P_fric3, w0)
        w1 = crankshaft.step_speed(w0, h, self.inertia, T_gas - T_fric, self.T_load0, self.gain,
                                   self.omega_ref)
        T_load = self.T_load0 + self.gain * (w1 - self.omega_ref)
        # works over the step at the mean speed: their sum is the kinetic energy change exactly
        turn = 0.5 * (w0 + w1) * h
        for k, T in enumerate((T_gas, T_fric, T_load)):
            self._work[k] += T * turn
        self._omega, self._torques = w1, (T_gas, T_fric, T_load)

    def compute_outputs(self):
        self.omega = self._omega
        self.T_gas, self.T_fric, self.T_load = self._torques
        self.W_gas, self.W_fric, self.W_load = self._work
        self.E_kin = 0.5 * self.inertia * self._omega**2
