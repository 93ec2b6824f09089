"""Strict reading of scenario values: one line naming the file, section, key and value.

A dimensional value is a string "number unit" ("95.4 mm", "2000 rpm", "480 K"): a bare
number would silently mean SI (``speed = 1800`` was 1800 rad/s), so it is refused.
Dimensionless values are plain numbers.
"""
from __future__ import annotations

import math

from ..units import UNITS


class ScenarioError(ValueError):
    """A scenario that cannot be run as written (the message is the one line to print)."""


def display_units(unit: str) -> dict:
    """{name: (factor, offset)} accepted for ``unit`` (its own name included)."""
    known = UNITS.get(unit)
    return {unit: (1.0, 0.0), **(known.display if known else {})}


def quantity(raw, unit: str | None, where: str, displays: dict | None = None,
             lo: float = -math.inf, hi: float = math.inf) -> float:
    """``raw`` in SI ``unit`` (None or "1": dimensionless), within [lo, hi].

    displays: {name: (factor, offset)} of the accepted units (default: ringfmu.units),
    e.g. the DisplayUnits of an FMU's modelDescription.xml.
    """
    dimensionless = unit in (None, "", "1")
    if displays is None:
        displays = display_units(unit or "1")
    valid = ", ".join(displays)
    if isinstance(raw, bool) or not isinstance(raw, (int, float, str)):
        kind = "number" if dimensionless else f"quantity (a string \"number unit\"; units: {valid})"
        raise ScenarioError(f"{where} = {raw!r} is not a {kind}")
    if not isinstance(raw, str):
        if not dimensionless:
            raise ScenarioError(f"{where} = {raw!r} has no unit; write it as \"{raw} {unit}\" "
                                f"(units: {valid})")
        value = float(raw)
    else:
        number, _, name = raw.strip().partition(" ")
        name = name.strip() or (None if not dimensionless else "1")
        try:
            number = float(number)
        except ValueError:
            raise ScenarioError(f"{where} = {raw!r} is not \"number unit\" (units: {valid}, "
                                f"a space between them)") from None
        if name is None:
            raise ScenarioError(f"{where} = {raw!r} has no unit (units: {valid})")
        if name == "1" and dimensionless:
            value = number
        elif name not in displays:
            raise ScenarioError(f"{where} = {raw!r}: unit '{name}' is not one of {valid}")
        else:
            factor, offset = displays[name]
            value = (number - offset) / factor
    if not (math.isfinite(value) and lo <= value <= hi):
        raise ScenarioError(f"{where} = {raw!r} is outside the valid range [{lo:g}, {hi:g}] "
                            f"{unit if not dimensionless else ''}".rstrip())
    return value


def integer(raw, where: str, lo: int = 1, hi: int = 10**9) -> int:
    if isinstance(raw, bool) or not isinstance(raw, int) or not lo <= raw <= hi:
        raise ScenarioError(f"{where} = {raw!r} is not a whole number in [{lo}, {hi}]")
    return raw


def boolean(raw, where: str) -> bool:
    if not isinstance(raw, bool):
        raise ScenarioError(f"{where} = {raw!r} is not true or false")
    return raw


def text(raw, where: str) -> str:
    if not isinstance(raw, str):
        raise ScenarioError(f"{where} = {raw!r} is not a string")
    return raw


def check_keys(table, valid, where: str):
    """Refuse a key of ``table`` that is not in ``valid``."""
    if not isinstance(table, dict):
        raise ScenarioError(f"{where} is {table!r}, not a table")
    for key in table:
        if key not in valid:
            raise ScenarioError(f"{where}: unknown key '{key}'; valid: {', '.join(valid)}")
