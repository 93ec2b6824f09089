"""The lubricant parameters every oil-handling unit declares (SAE 10W40 of seed 003 Table 2)."""
from __future__ import annotations

from ...physics import oil as oil_props
from ..interface import parameter

OIL = (
    parameter("nu40", 91.057e-6, "m2/s", "Oil kinematic viscosity at 40 degC",
              min=1e-7, max=1e-2),
    parameter("nu100", 14.0e-6, "m2/s", "Oil kinematic viscosity at 100 degC",
              min=1e-7, max=1e-2),
    parameter("rho40", 866.0, "kg/m3", "Oil density at 40 degC", min=500.0, max=1500.0),
    parameter("alpha0", 1e-8, "1/Pa", "Pressure-viscosity coefficient", min=0.0, max=1e-6),
)


def oil_problems(slave) -> list[str]:
    if not slave.nu100 < slave.nu40:
        return [f"nu100 = {slave.nu100:g} m2/s must be below nu40 = {slave.nu40:g} m2/s"]
    return []


def make_oil(slave) -> oil_props.Oil:
    return oil_props.from_viscosity_grades(slave.nu40, slave.nu100, slave.rho40, slave.alpha0)
