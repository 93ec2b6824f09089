"""CrankKinematics unit: slider-crank with piston-pin offset (physics: seed 003 Eq. 1-3)."""
from __future__ import annotations

import math

from ...physics import kinematics
from ..interface import FmiError, input_, output, parameter
from ..slave import RingSlave

# Isuzu 4JJ1 (seed 003 Table 1); rod length and offset are not published there:
# 173 mm gives a crank-to-rod ratio of 0.30, typical of truck diesels, and 0.6 mm is a
# usual thrust-side pin offset for this bore.
BORE = parameter("bore", 0.0954, "m", "Cylinder bore", display_unit="mm", min=1e-3, max=2.0)
GEOMETRY = (
    BORE,
    parameter("stroke", 0.1049, "m", "Nominal stroke (twice the crank radius)", display_unit="mm",
              min=1e-3, max=5.0),
    parameter("rod_length", 0.173, "m", "Connecting-rod length between pin centres",
              display_unit="mm", min=1e-3, max=10.0),
    parameter("pin_offset", 0.0006, "m", "Piston-pin offset d (seed 003 Eq. 3)",
              display_unit="mm", min=-0.05, max=0.05),
    parameter("compression_ratio", 17.5, None, "Geometric compression ratio V_BDC/V_TDC",
              min=1.5, max=40.0),
)


def geometry_problems(slave) -> list[str]:
    """Cross-checks of the GEOMETRY parameters of a slave."""
    return kinematics.check_geometry(crank_geometry(slave))


def crank_geometry(slave) -> kinematics.CrankGeometry:
    """The CrankGeometry described by a slave's GEOMETRY parameters."""
    return kinematics.CrankGeometry(slave.bore, slave.stroke, slave.rod_length,
                                    slave.pin_offset, slave.compression_ratio)

CYCLE_MAX = 2**31 - 1  # the largest fmi2Integer


class CrankKinematics(RingSlave):
    """Crank angle and exact piston motion from the engine speed."""

    description = ("Slider-crank kinematics with piston-pin offset, exact (seed 003 Eq. 1-3): "
                   "crank angle, piston position/velocity/acceleration, rod angle, volume")
    default_experiment_times = (0.0, 0.06, 2.0 / 3.0 * 1e-4)
    interface = GEOMETRY + (
        parameter("theta_start", 0.0, "deg", "Crank angle at t = 0 (360 = firing TDC)",
                  min=0.0, max=719.999999),
        input_("omega", 2000.0 * math.pi / 30.0, "rad/s", "Crank angular speed",
               display_unit="rpm", min=0.0, max=2000.0),
        output("theta", "deg", "Crank angle in [0, 720), 360 = firing TDC"),
        output("cycle", None, "Completed engine cycles since t = 0", type_=int),
        output("x_p", "m", "Piston distance below its TDC position", display_unit="mm"),
        output("v_p", "m/s", "Piston velocity, positive toward the crankcase", depends=("omega",)),
        output("a_p", "m/s2", "Piston acceleration, positive toward the crankcase",
               depends=("omega",)),
        output("beta", "rad", "Connecting-rod angle to the cylinder axis", display_unit="deg"),
        output("V_cyl", "m3", "Cylinder volume above the piston", display_unit="cm3"),
    )
    shared_state = ("geom",)

    def check_parameters(self):
        return geometry_problems(self)

    def setup(self):
        self.geom = crank_geometry(self)
        self._theta = self.theta_start
        self._cycle = 0

    def step(self, t, h):
        theta = self._theta + math.degrees(self.omega * h)
        if not (math.isfinite(theta) and self._cycle + theta // 720.0 <= CYCLE_MAX):
            raise FmiError(f"a step of {h:g} s at omega = {self.omega:g} rad/s takes the Integer "
                           f"output cycle past {CYCLE_MAX}; valid: steps that keep it within "
                           f"[0, {CYCLE_MAX}]")
        turns = int(theta // 720.0)
        self._theta, self._cycle = theta - 720.0 * turns, self._cycle + turns

    def compute_outputs(self):
        self.theta, self.cycle = self._theta, self._cycle
        x, v, a, beta = kinematics.piston_motion(self.geom, math.radians(self._theta), self.omega)
        self.x_p, self.v_p, self.a_p, self.beta = float(x), float(v), float(a), float(beta)
        self.V_cyl = float(kinematics.cylinder_volume(self.geom, x))
