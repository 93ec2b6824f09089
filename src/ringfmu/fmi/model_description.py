"""modelDescription.xml of a unit, derived from its declared interface (lxml).

pythonfmu 0.7.0 writes no units, no InitialUnknowns and no dependencies; this module
writes the whole FMI 2.0 description instead: UnitDefinitions with base units and
display units, unit/displayUnit/min/max on every Real, legal variability and initial
for every type, and a ModelStructure whose Outputs list the inputs each output feeds
through and whose InitialUnknowns list what each output is computed from.
"""
from __future__ import annotations

import datetime

from lxml import etree

from .interface import Var
from .si_units import UNITS

LOG_CATEGORIES = {
    "logStatusWarning": "Messages with fmi2Warning status",
    "logStatusError": "Messages with fmi2Error status",
    "logAll": "All messages",
}


def _fmt(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _unit_definitions(root, interface):
    used = sorted({v.unit for v in interface if v.unit})
    if not used:
        return
    defs = etree.SubElement(root, "UnitDefinitions")
    for name in used:
        unit = UNITS[name]
        el = etree.SubElement(defs, "Unit", name=name)
        base = {k: str(e) for k, e in unit.base.items()}
        if unit.factor != 1.0:
            base["factor"] = repr(unit.factor)
        if unit.offset != 0.0:
            base["offset"] = repr(unit.offset)
        etree.SubElement(el, "BaseUnit", base)
        for dname, (factor, offset) in unit.display.items():
            attrs = {"name": dname, "factor": repr(factor)}
            if offset:
                attrs["offset"] = repr(offset)
            etree.SubElement(el, "DisplayUnit", attrs)


def _scalar_variable(parent, var: Var, vr: int):
    attrs = {"name": var.name, "valueReference": str(vr), "causality": var.causality,
             "variability": var.fmi_variability}
    if var.description:
        attrs["description"] = var.description
    if var.initial and var.causality != "input":
        attrs["initial"] = var.initial
    sv = etree.SubElement(parent, "ScalarVariable", attrs)
    typed = {}
    if var.type is float:
        if var.unit:
            typed["unit"] = var.unit
        if var.display_unit:
            typed["displayUnit"] = var.display_unit
    if var.type in (float, int):
        if var.min is not None:
            typed["min"] = _fmt(var.type(var.min))
        if var.max is not None:
            typed["max"] = _fmt(var.type(var.max))
    if var.start is not None and var.initial != "calculated":
        typed["start"] = _fmt(var.start)
    etree.SubElement(sv, var.fmi_type, typed)


def _unknowns(structure, tag, entries):
    if not entries:
        return
    el = etree.SubElement(structure, tag)
    for index, deps in entries:
        attrs = {"index": str(index), "dependencies": " ".join(str(d) for d in deps)}
        if deps:
            attrs["dependenciesKind"] = " ".join("dependent" for _ in deps)
        etree.SubElement(el, "Unknown", attrs)


def model_description(cls, guid: str, generation_tool: str) -> bytes:
    """modelDescription.xml of a RingSlave subclass.

    Parameters
    ----------
    cls : type
        The unit class (its ``interface``, ``description`` and ``default_experiment_times``).
    guid : str
        The FMU's GUID.
    generation_tool : str
        Tool name and version written into the description.

    Returns
    -------
    bytes
        The XML document, UTF-8.
    """
    interface = cls.interface
    index = {v.name: i + 1 for i, v in enumerate(interface)}  # ScalarVariable index, 1-based
    if len(index) != len(interface):
        names = [v.name for v in interface]
        raise ValueError(f"{cls.__name__} declares {sorted({n for n in names if names.count(n) > 1})} twice")
    for v in interface:
        for dep in v.depends:
            if dep not in index or interface[index[dep] - 1].causality != "input":
                raise ValueError(f"{cls.__name__}.{v.name} depends on {dep!r}, which is no input")
    now = datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0)
    root = etree.Element("fmiModelDescription", {
        "fmiVersion": "2.0", "modelName": cls.__name__, "guid": guid,
        "description": cls.description, "author": "ringfmu",
        "version": _package_version(), "generationTool": generation_tool,
        "generationDateAndTime": now.isoformat().replace("+00:00", "Z"),
        "variableNamingConvention": "structured", "numberOfEventIndicators": "0"})
    etree.SubElement(root, "CoSimulation", {
        "modelIdentifier": cls.__name__, "needsExecutionTool": "true",
        "canHandleVariableCommunicationStepSize": "true", "canInterpolateInputs": "false",
        "maxOutputDerivativeOrder": "0", "canRunAsynchronuously": "false",
        "canBeInstantiatedOnlyOncePerProcess": "false",
        "canNotUseMemoryManagementFunctions": "true", "canGetAndSetFMUstate": "true",
        "canSerializeFMUstate": "true", "providesDirectionalDerivative": "false"})
    _unit_definitions(root, interface)
    cats = etree.SubElement(root, "LogCategories")
    for name, text in LOG_CATEGORIES.items():
        etree.SubElement(cats, "Category", name=name, description=text)
    start, stop, step = cls.default_experiment_times
    etree.SubElement(root, "DefaultExperiment", startTime=repr(start), stopTime=repr(stop),
                     stepSize=repr(step))
    variables = etree.SubElement(root, "ModelVariables")
    for vr, var in enumerate(interface):
        _scalar_variable(variables, var, vr)
    structure = etree.SubElement(root, "ModelStructure")
    outputs = [v for v in interface if v.causality == "output"]
    params = [index[v.name] for v in interface if v.causality == "parameter"]
    _unknowns(structure, "Outputs", [(index[v.name], [index[d] for d in v.depends]) for v in outputs])
    # at initialization an output is computed from the parameters and the inputs it feeds through
    _unknowns(structure, "InitialUnknowns",
              [(index[v.name], sorted(params + [index[d] for d in v.depends])) for v in outputs])
    return etree.tostring(root, pretty_print=True, xml_declaration=True, encoding="UTF-8")


def _package_version() -> str:
    from .. import __version__

    return __version__
