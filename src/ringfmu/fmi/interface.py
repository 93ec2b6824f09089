"""Declaration of a unit's variables: the one source of truth for its FMI interface.

A slave lists :class:`Var` entries; the slave base registers them with pythonfmu,
validates every value set against them, and the build derives modelDescription.xml
(units, ModelStructure and dependencies included) from the same list.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from .si_units import UNITS

TYPES = {float: "Real", int: "Integer", bool: "Boolean", str: "String"}


class FmiError(Exception):
    """Invalid use or value; the binary answers it with fmi2Error and logs the text."""


@dataclass(frozen=True)
class Var:
    """One FMI scalar variable.

    Attributes
    ----------
    name : str
        Variable name, also the attribute of the slave that holds its value.
    causality : str
        "parameter", "input" or "output".
    type : type
        float, int, bool or str.
    start : Any
        Start value (parameters and inputs); None for calculated outputs.
    unit, display_unit : str
        SI unit (a key of :data:`~ringfmu.fmi.si_units.UNITS`) and preferred display unit.
    description : str
        What the variable is.
    min, max : float
        Valid range, checked on every set; None for unbounded.
    choices : tuple
        Valid values of a String variable.
    depends : tuple of str
        Inputs an output depends on directly (feedthrough) within a step.
    variability : str
        FMI variability; defaults by causality and type.
    """

    name: str
    causality: str
    type: type = float
    start: Any = None
    unit: str | None = None
    display_unit: str | None = None
    description: str = ""
    min: float | None = None
    max: float | None = None
    choices: tuple = ()
    depends: tuple = ()
    variability: str | None = None

    def __post_init__(self):
        if self.unit is not None and self.unit not in UNITS:
            raise ValueError(f"{self.name}: unknown unit {self.unit!r}")
        if self.display_unit is not None and self.display_unit not in UNITS[self.unit].display:
            raise ValueError(f"{self.name}: {self.display_unit!r} is no display unit of {self.unit}")

    @property
    def fmi_type(self) -> str:
        return TYPES[self.type]

    @property
    def fmi_variability(self) -> str:
        if self.variability:
            return self.variability
        if self.causality == "parameter":
            return "fixed"
        return "continuous" if self.type is float else "discrete"

    @property
    def initial(self) -> str | None:
        if self.causality == "parameter":
            return "exact"
        if self.causality == "output":
            return "calculated"
        return None

    def range_text(self) -> str:
        if self.choices:
            return "one of " + ", ".join(repr(c) for c in self.choices)
        lo = "-inf" if self.min is None else f"{self.min:g}"
        hi = "inf" if self.max is None else f"{self.max:g}"
        return f"[{lo}, {hi}]" + (f" {self.unit}" if self.unit else "")

    def check(self, value) -> Any:
        """The value converted to the variable's type, or FmiError naming it and the range."""
        if self.type is float:
            value = float(value)
            if not math.isfinite(value):
                raise FmiError(f"{self.name} = {value} is not finite; valid range {self.range_text()}")
        elif self.type is int:
            value = int(value)
        elif self.type is bool:
            value = bool(value)
        else:
            value = str(value)
            if self.choices and value not in self.choices:
                raise FmiError(f"{self.name} = {value!r} is not valid; valid range {self.range_text()}")
            return value
        if (self.min is not None and value < self.min) or (self.max is not None and value > self.max):
            unit = f" {self.unit}" if self.unit else ""
            raise FmiError(f"{self.name} = {value:g}{unit} is outside the valid range {self.range_text()}")
        return value


def parameter(name, start, unit=None, description="", **kw) -> Var:
    """A fixed parameter, set before initialization."""
    return Var(name, "parameter", type(start), start, unit, description=description, **kw)


def input_(name, start, unit=None, description="", **kw) -> Var:
    """An input, set before any step."""
    return Var(name, "input", type(start), start, unit, description=description, **kw)


def output(name, unit=None, description="", depends=(), type_=float, **kw) -> Var:
    """A calculated output; ``depends`` names the inputs it feeds through directly."""
    return Var(name, "output", type_, None, unit, description=description, depends=tuple(depends), **kw)
