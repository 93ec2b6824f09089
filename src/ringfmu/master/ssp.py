"""The ring pack as an SSP 1.0 system (`RingPack.ssp`) that other tools can load.

The archive holds ``SystemStructure.ssd`` (every unit a component with all its
parameters, inputs and outputs declared as connectors, every connection, the units, a
default experiment) and ``resources/``: the FMUs and one parameter set (``.ssv``) per
component and scenario, bound at the component (names without prefix), the flat form
libcosim and fmpy read.  The default SSD binds the first scenario; ``<scenario>.ssd``
beside it binds each scenario's sets (SSP 1.0 lets an archive hold several SSDs), so
that every scenario can be opened as it is.  Written with lxml; validated against the SSP 1.0 schemas that
fmpy ships.
"""
from __future__ import annotations

import math
import os
import zipfile
from pathlib import Path

from fmpy import read_model_description
from lxml import etree

SSD = "http://ssp-standard.org/SSP1/SystemStructureDescription"
SSC = "http://ssp-standard.org/SSP1/SystemStructureCommon"
SSV = "http://ssp-standard.org/SSP1/SystemStructureParameterValues"
#: OMSimulator's vendor namespace; its importer matches the prefix "oms:" literally
OMS = "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"
_KINDS = ("parameter", "input", "output")
_BASE = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")
_PARSE = {"Real": float, "Integer": int, "Boolean": lambda raw: raw == "true", "String": str}


def interface(fmu) -> tuple[dict, dict]:
    """An FMU's variables (name -> fmpy ModelVariable, parameters, inputs and outputs) and
    its unit definitions (name -> fmpy Unit), from its modelDescription.xml."""
    md = read_model_description(str(fmu), validate=False)
    return ({v.name: v for v in md.modelVariables if v.causality in _KINDS},
            {u.name: u for u in md.unitDefinitions})


def _typed(parent, ns, var, value=None):
    el = etree.SubElement(parent, f"{{{ns}}}{var.type}")
    if value is not None:
        el.set("value", str(value).lower() if var.type == "Boolean"
               else repr(float(value)) if var.type == "Real" else str(value))
    if var.type == "Real" and var.unit:
        el.set("unit", var.unit)
    return el


def _units(parent, ns_units, definitions: dict):
    units = etree.SubElement(parent, ns_units)
    for name in sorted(definitions):
        b = definitions[name].baseUnit
        el = etree.SubElement(units, f"{{{SSC}}}Unit", name=name)
        base = {k: str(getattr(b, k)) for k in _BASE if b is not None and getattr(b, k)}
        if b is not None and b.factor != 1.0:
            base["factor"] = repr(b.factor)
        if b is not None and b.offset != 0.0:
            base["offset"] = repr(b.offset)
        etree.SubElement(el, f"{{{SSC}}}BaseUnit", base)


def parameter_set(fmu, values: dict, name: str) -> bytes:
    """An .ssv ParameterSet with a unit's parameter values (SI), named by its scenario
    alone: every unit's set of one scenario has that name, so that a tool choosing sets
    by one name (ecos) selects the whole scenario."""
    spec, definitions = interface(fmu)
    root = etree.Element(f"{{{SSV}}}ParameterSet", nsmap={"ssv": SSV, "ssc": SSC},
                         version="1.0", name=name)
    params = etree.SubElement(root, f"{{{SSV}}}Parameters")
    used = {}
    for key, value in sorted(values.items()):
        var = spec[key]
        p = etree.SubElement(params, f"{{{SSV}}}Parameter", name=key)
        _typed(p, SSV, var, value)
        if var.type == "Real" and var.unit in definitions:
            used[var.unit] = definitions[var.unit]
    if used:
        _units(root, f"{{{SSV}}}Units", used)
    return etree.tostring(root, xml_declaration=True, encoding="UTF-8", pretty_print=True)


def _omsimulator_annotation(system, step: float):
    """OMSimulator takes a system's type from its vendor annotation and refuses a system
    without one ("[NewSystem] internal error"): a fixed-step co-simulation master
    ("oms-ma", its weakly coupled system) at the scenario's step.  Other tools skip
    annotations of a type they do not know (SSP 1.0 §5.3)."""
    notes = etree.SubElement(system, f"{{{SSD}}}Annotations")
    note = etree.SubElement(notes, f"{{{SSC}}}Annotation", type="org.openmodelica")
    info = etree.SubElement(etree.SubElement(note, f"{{{OMS}}}Annotations"),
                            f"{{{OMS}}}SimulationInformation")
    etree.SubElement(info, f"{{{OMS}}}FixedStepMaster", description="oms-ma", stepSize=repr(step),
                     absoluteTolerance="0.0001", relativeTolerance="0.0001")


def system_description(fmu_paths: dict, connections, parameter_sets: dict, stop_time: float,
                       name="RingPack", step: float | None = None):
    """SystemStructure.ssd (bytes) for the units (name -> FMU, in order), their connections
    and .ssv files; ``step`` [s] the communication step a tool should use (default: a
    thousandth of the stop time).

    String variables are no connectors: OMSimulator refuses String connectors, SSP 1.0
    needs none for a parameter a set gives (the .ssv binds by name), and no String is
    ever connected."""
    root = etree.Element(f"{{{SSD}}}SystemStructureDescription",
                         nsmap={"ssd": SSD, "ssc": SSC, "oms": OMS}, version="1.0", name=name)
    system = etree.SubElement(root, f"{{{SSD}}}System", name=name)
    elements = etree.SubElement(system, f"{{{SSD}}}Elements")
    used = {}
    units = list(fmu_paths)
    for unit in units:
        spec, definitions = interface(fmu_paths[unit])
        comp = etree.SubElement(elements, f"{{{SSD}}}Component", name=unit,
                                type="application/x-fmu-sharedlibrary", source=f"resources/{unit}.fmu")
        conns = etree.SubElement(comp, f"{{{SSD}}}Connectors")
        for var in (v for v in spec.values() if v.type != "String"):
            c = etree.SubElement(conns, f"{{{SSD}}}Connector", name=var.name, kind=var.causality)
            _typed(c, SSC, var)
            if var.type == "Real" and var.unit in definitions:
                used[var.unit] = definitions[var.unit]
        if unit in parameter_sets:
            binds = etree.SubElement(comp, f"{{{SSD}}}ParameterBindings")
            etree.SubElement(binds, f"{{{SSD}}}ParameterBinding", source=parameter_sets[unit])
    links = etree.SubElement(system, f"{{{SSD}}}Connections")
    for src, out, dst, inp in connections:
        if src in units and dst in units:
            etree.SubElement(links, f"{{{SSD}}}Connection", startElement=src, startConnector=out,
                             endElement=dst, endConnector=inp)
    _omsimulator_annotation(system, step if step is not None else stop_time / 1000.0)
    _units(root, f"{{{SSD}}}Units", used)
    etree.SubElement(root, f"{{{SSD}}}DefaultExperiment", startTime="0.0", stopTime=repr(stop_time))
    return etree.tostring(root, xml_declaration=True, encoding="UTF-8", pretty_print=True)


def write_ssp(path, fmu_paths: dict, connections, scenarios=(), stop_time=0.12, name="RingPack") -> Path:
    """Write the .ssp archive: ``SystemStructure.ssd`` binds the first scenario's
    parameter sets, and each scenario has its own SSD too, ``<scenario>.ssd`` (an SSP
    may hold several; a tool opens the one named), binding its sets.

    Parameters
    ----------
    fmu_paths : dict
        unit name -> built FMU, in coupling order.
    connections : iterable of (source unit, output, target unit, input)
    scenarios : sequence of master.scenario.Scenario
        Their parameter values go to resources/<scenario>/<unit>.ssv.
    stop_time : float
        DefaultExperiment stop time [s].
    """
    path = Path(path)
    units = list(fmu_paths)
    files, ssds = {}, {}
    for k, sc in enumerate(scenarios):
        bound = {}
        for unit in units:
            # parameters and the start values of inputs (e.g. the crank's speed)
            values = sc.start_values.get(unit, {})
            ref = f"resources/{sc.path.stem}/{unit}.ssv"
            files[ref] = parameter_set(fmu_paths[unit], values, sc.path.stem)
            bound[unit] = ref
        ssd = system_description(fmu_paths, connections, bound, stop_time, name=name,
                                 step=math.radians(sc.step_deg) / sc.speed)
        ssds[f"{sc.path.stem}.ssd"] = ssd
        if k == 0:
            ssds["SystemStructure.ssd"] = ssd
    if not scenarios:
        ssds["SystemStructure.ssd"] = system_description(fmu_paths, connections, {}, stop_time, name=name)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")  # renamed into place when whole
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        for member, ssd in ssds.items():
            z.writestr(member, ssd)
        for unit, fmu in fmu_paths.items():
            z.write(fmu, f"resources/{unit}.fmu")
        for ref, data in files.items():
            z.writestr(ref, data)
    os.replace(tmp, path)
    return path


def read(path, parameter_set: str | None = None, ssd_name: str = "SystemStructure.ssd"):
    """Units (in element order), connections and start values of an .ssp.

    parameter_set: the folder under resources/ of the .ssv files to apply (a scenario's
    name); default the ones the SSD ``ssd_name`` binds.  Returns (units, connections,
    start_values).
    """
    with zipfile.ZipFile(path) as z:
        ssd = etree.fromstring(z.read(ssd_name))
        ns = {"ssd": SSD, "ssv": SSV}
        units, starts = [], {}
        for comp in ssd.iterfind(".//ssd:Elements/ssd:Component", ns):
            name = comp.get("name")
            units.append(name)
            binding = comp.find("ssd:ParameterBindings/ssd:ParameterBinding", ns)
            source = (f"resources/{parameter_set}/{name}.ssv" if parameter_set
                      else binding.get("source") if binding is not None else None)
            starts[name] = _values(z.read(source)) if source else {}
        connections = tuple((c.get("startElement"), c.get("startConnector"), c.get("endElement"),
                             c.get("endConnector"))
                            for c in ssd.iterfind(".//ssd:Connections/ssd:Connection", ns))
    return units, connections, starts


def _values(ssv: bytes) -> dict:
    """{name: value} of an .ssv, typed by its own elements (ssv:Real, ...)."""
    out = {}
    for p in etree.fromstring(ssv).iterfind(f".//{{{SSV}}}Parameter"):
        typed = p[0]
        out[p.get("name")] = _PARSE[etree.QName(typed).localname](typed.get("value"))
    return out


def validate(path) -> list[str]:
    """Problems of an .ssp against the SSP 1.0 schemas fmpy ships (empty: valid)."""
    import fmpy

    schema_dir = Path(fmpy.__file__).parent / "ssp" / "schema"
    problems = []
    with zipfile.ZipFile(path) as z:
        checks = [(n, "SystemStructureDescription.xsd") for n in z.namelist() if n.endswith(".ssd")]
        checks += [(n, "SystemStructureParameterValues.xsd") for n in z.namelist() if n.endswith(".ssv")]
        for member, xsd in checks:
            schema = etree.XMLSchema(etree.parse(str(schema_dir / xsd)))
            doc = etree.fromstring(z.read(member))
            if not schema.validate(doc):
                problems += [f"{member}: {e.message}" for e in schema.error_log]
    return problems
