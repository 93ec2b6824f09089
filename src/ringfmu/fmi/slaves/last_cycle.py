"""The inputs of a unit's last whole engine cycle, kept step by step for a settle (a unit
that solves for its own periodic state replays them; seed 000 §4.3's slow oil).  Plain
lists and floats on the unit, so that its FMU state holds data only."""
from __future__ import annotations

from ..interface import FmiError


def keep(steps: list, length: float, h: float, values: tuple, period: float) -> float:
    """Append (h, values) to ``steps`` and drop the oldest beyond ``period`` [s]; returns
    the time the kept steps cover [s]."""
    steps.append((h, values))
    length += h
    while length - steps[0][0] >= period * (1.0 - 1e-9):
        length -= steps.pop(0)[0]
    return length


def covers(length: float, period: float) -> bool:
    """Whether the kept steps make a whole cycle."""
    return length >= period * (1.0 - 1e-6)


def recorded(steps: list, length: float, period: float, what: str, t: float):
    """The kept steps' inputs and lengths, ([values], [h]), for a settle of ``what`` at
    t [s]; FmiError (one line) when they make no whole cycle yet."""
    if not covers(length, period):
        raise FmiError(f"settle of {what} at t = {t:g} s: the unit has stepped {length:g} s of "
                       f"the engine cycle it settles over, 4 pi / omega = {period:g} s; valid: "
                       f"a rising edge after at least one whole cycle")
    return [v for _, v in steps], [h for h, _ in steps]
