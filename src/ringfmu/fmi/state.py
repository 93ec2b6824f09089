"""FMU states that say whose they are, and bytes that can only hold data.

A state is ``{"format", "unit", "guid", "values"}``: the unit's class name and the FMU's
GUID (empty outside an FMU) are checked when a state is set or deserialized, so that a
state of another unit, of another build or of another format is refused with one line.
Serialized bytes hold no ``shared_state`` (objects the unit builds from its parameters
in setup; the receiving instance rebuilds or reuses them) and are read by
``ringfmu.datapickle``: numbers, arrays and the dataclasses of the unit's own physics.
A crafted pickle that names any other callable (``os.system``, ``builtins.eval``, a
torch loader, ...) is refused before anything of it runs.
"""
from __future__ import annotations

from .. import datapickle
from .interface import FmiError

FORMAT = 1


def wrap(unit: str, guid: str, values: dict) -> dict:
    return {"format": FORMAT, "unit": unit, "guid": guid, "values": values}


def check(state, unit: str, guid: str) -> dict:
    """The values of ``state`` if it is a state of this unit and build; else FmiError."""
    if not (isinstance(state, dict) and set(state) == {"format", "unit", "guid", "values"}
            and isinstance(state["values"], dict)):
        raise FmiError("the FMU state is not a ringfmu unit state (format, unit, guid, values)")
    if state["format"] != FORMAT:
        raise FmiError(f"FMU state format {state['format']!r} is not this build's format {FORMAT}")
    if state["unit"] != unit or state["guid"] != guid:
        raise FmiError(f"FMU state of {state['unit']} {state['guid'] or '(in-process)'} cannot be "
                       f"set on {unit} {guid or '(in-process)'}: a state belongs to its own unit "
                       f"and build")
    return state["values"]


def to_bytes(state: dict, shared) -> bytes:
    values = {k: v for k, v in state["values"].items() if k not in shared}
    return datapickle.dumps({**state, "values": values})


def from_bytes(data: bytes, package: str):
    try:
        return datapickle.loads(data, prefix=f"{package}.physics.")
    except datapickle.UnsafePickle as err:
        raise FmiError(f"FMU state bytes refused: {err}") from None
