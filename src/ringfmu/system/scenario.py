"""Scenario files (TOML): the ring-pack description, the units' own settings, the run.

Sections: ``name``; the ring-pack description (``description`` lists its sections), or
``ring_pack = "file.toml"`` naming the scenario that holds it;
``[system] units`` (default: the ring pack of ``wiring.DEFAULT_SYSTEM``); ``[units.X]``
settings of unit X that the description does not give (its operating point, discharge
coefficients, grids), read against the unit's ``modelDescription.xml`` (names, types,
units, ranges); ``[run]``.  Everything is read strictly: an unknown section or key, a
dimensional value without a unit, a malformed value, a TOML syntax error or a
description that contradicts itself is one ``ScenarioError`` line naming the file,
the section and the key.  A ring-pack fact is set once, in the description: a unit
section that sets a derived parameter again is refused.
"""
from __future__ import annotations

import hashlib
import math
import tomllib
from pathlib import Path

from ..master import ssp
from ..master.execution import fmu_paths
from ..master.ordering import coupling_order
from ..master.scenario import Scenario
from . import derive, description, wiring
from .values import ScenarioError, boolean, check_keys, integer, quantity, text

RUN_KEYS = ("cycles", "step", "slow_step", "replay", "periodic_tol", "check_every", "iterations",
            "iteration_tol", "slow_units")
TOP_KEYS = ("name", "ring_pack", "run", "system", "units", *description.SCHEMA)


def read_toml(path) -> dict:
    path = Path(path)
    if not path.is_file():
        raise ScenarioError(f"{path}: {'is a directory, not' if path.is_dir() else 'no such'} "
                            f"scenario file")
    try:
        return tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as err:
        raise ScenarioError(f"{path}: TOML syntax error: {err}") from None
    except UnicodeDecodeError:
        raise ScenarioError(f"{path}: not a text (UTF-8) file") from None


def interfaces(units, fmu_dir, given=None) -> dict:
    """{unit: ({variable name: fmpy ModelVariable}, its display units)}, from the FMUs'
    modelDescription.xml (where ``cosim.fmu_paths`` finds them)."""
    try:
        paths = fmu_paths(fmu_dir, units, given)
    except FileNotFoundError as err:
        raise ScenarioError(str(err)) from None
    out = {}
    for unit, fmu in paths.items():
        variables, definitions = ssp.interface(fmu)
        displays = {name: {name: (1.0, 0.0), **{d.name: (d.factor, d.offset) for d in u.displayUnits}}
                    for name, u in definitions.items()}
        out[unit] = (variables, displays)
    return out


def _setting(var, raw, where, displays, base: Path):
    lo = float(var.min) if var.min is not None else -math.inf
    hi = float(var.max) if var.max is not None else math.inf
    if var.type == "Real":
        return quantity(raw, var.unit, where, displays.get(var.unit) if var.unit else None, lo, hi)
    if var.type in ("Integer", "Enumeration"):
        return integer(raw, where, lo=int(max(lo, -2**31)), hi=int(min(hi, 2**31 - 1)))
    if var.type == "Boolean":
        return boolean(raw, where)
    value = text(raw, where)
    return str((base / value).resolve()) if var.name.endswith("_file") and value else value


def unit_settings(path, sections, units, known, derived) -> dict:
    """{unit: {variable: value}} of the ``[units.X]`` tables, refusing a derived parameter."""
    check_keys(sections, units, f"{path}: [units] (units of [system])")
    out = {}
    for unit, table in sections.items():
        variables, displays = known[unit]
        settable = [n for n, v in variables.items() if v.causality in ("parameter", "input")]
        check_keys(table, settable, f"{path}: [units.{unit}]")
        out[unit] = {}
        for key, raw in table.items():
            if key in derived.get(unit, {}):
                raise ScenarioError(f"{path}: [units.{unit}] {key} is derived from the ring-pack "
                                    f"description; set the ring pack's value there, once")
            out[unit][key] = _setting(variables[key], raw, f"{path}: [units.{unit}] {key}",
                                      displays, path.parent)
    return out


def _foreign_fmus(path, table, units) -> dict:
    """``[system] fmus``: unit -> FMU file of a unit not built by ringfmu (from the scenario's
    folder)."""
    check_keys(table, units, f"{path}: [system] fmus (units of [system] units)")
    return {u: (path.parent / text(f, f"{path}: [system] fmus {u}")).resolve() for u, f in table.items()}


def _connections(path, pairs, known) -> tuple:
    """``[system] connections = [["Unit.output", "Unit.input"], ...]``: couplings beyond the
    ring pack's, each checked against the units' modelDescription.xml."""
    where = f"{path}: [system] connections"
    if not isinstance(pairs, list):
        raise ScenarioError(f"{where} = {pairs!r} must be a list of [\"Unit.output\", \"Unit.input\"]")
    out = []
    for pair in pairs:
        if not (isinstance(pair, list) and len(pair) == 2 and all(isinstance(p, str) and "." in p
                                                                  for p in pair)):
            raise ScenarioError(f"{where}: {pair!r} is not [\"Unit.output\", \"Unit.input\"]")
        (src, out_name), (dst, in_name) = (p.split(".", 1) for p in pair)
        for unit, port, causality in ((src, out_name, "output"), (dst, in_name, "input")):
            if unit not in known:
                raise ScenarioError(f"{where}: {pair!r} names {unit}, not a unit of [system] units")
            var = known[unit][0].get(port)
            if var is None or var.causality != causality:
                valid = sorted(n for n, v in known[unit][0].items() if v.causality == causality)
                raise ScenarioError(f"{where}: {unit}.{port} is no {causality} of {unit}; valid: "
                                    f"{', '.join(valid)}")
        out.append((src, out_name, dst, in_name))
    return tuple(out)


def _run(path, run, units) -> dict:
    check_keys(run, RUN_KEYS, f"{path}: [run]")
    w = f"{path}: [run]"
    step = quantity(run.get("step", "0.5 deg"), "deg", f"{w} step", lo=1e-3, hi=10.0)
    slow = quantity(run.get("slow_step", f"{step} deg"), "deg", f"{w} slow_step", lo=step, hi=90.0)
    slow_units = run.get("slow_units", [u for u in wiring.SLOW_UNITS if u in units])
    if not isinstance(slow_units, list) or not set(slow_units) <= set(units):
        raise ScenarioError(f"{w} slow_units = {slow_units!r} must list units of [system] "
                            f"({', '.join(units)})")
    return dict(cycles=integer(run.get("cycles", 2), f"{w} cycles", lo=1), step_deg=step,
                slow_step_deg=slow, slow_units=tuple(slow_units),
                replay=boolean(run.get("replay", False), f"{w} replay"),
                periodic_tol=quantity(run.get("periodic_tol", 1e-3), None, f"{w} periodic_tol", lo=0.0, hi=1.0),
                check_every=integer(run.get("check_every", 50), f"{w} check_every", lo=1),
                iterations=integer(run.get("iterations", 1), f"{w} iterations", lo=1, hi=100),
                iteration_tol=quantity(run.get("iteration_tol", 1e-6), None, f"{w} iteration_tol",
                                       lo=0.0, hi=1.0))


def _description(path: Path, data: dict) -> description.Description:
    """The file's ring-pack description, or with ``ring_pack = "other.toml"`` that file's
    (the same engine in another system, without restating it)."""
    if "ring_pack" not in data:
        return description.from_toml(data, str(path))
    restated = [k for k in description.SCHEMA if k in data]
    if restated:
        raise ScenarioError(f"{path}: ring_pack = {data['ring_pack']!r} gives the ring pack, yet the "
                            f"file restates [{'], ['.join(restated)}]; state it in one place")
    other = path.parent / text(data["ring_pack"], f"{path}: ring_pack")
    return description.from_toml(read_toml(other), str(other))


def load(path, fmu_dir="fmus") -> Scenario:
    """Read a scenario against the FMUs in ``fmu_dir``; raises ScenarioError (one line)."""
    path = Path(path)
    data = read_toml(path)
    check_keys(data, TOP_KEYS, f"{path}: top level")
    desc = _description(path, data)
    system = data.get("system", {})
    check_keys(system, ["units", "fmus", "connections"], f"{path}: [system]")
    listed = system.get("units", list(wiring.DEFAULT_SYSTEM))
    if not isinstance(listed, list) or not listed or len(set(listed)) != len(listed):
        raise ScenarioError(f"{path}: [system] units = {listed!r} must list units, each once")
    files = _foreign_fmus(path, system.get("fmus", {}), listed)
    known = interfaces(listed, fmu_dir, files)
    connections = wiring.connections(listed) + _connections(path, system.get("connections", []), known)
    for unit, sources in wiring.unfed(listed, connections).items():
        raise ScenarioError(f"{path}: [system] units lists {unit} but none of the units that "
                            f"put oil into it ({', '.join(sources)}): it would hold none; list "
                            f"one of them too, or leave {unit} out")
    derived = derive.unit_parameters(desc, listed)
    for unit, values in derived.items():
        missing = sorted(set(values) - set(known[unit][0]))
        if missing:
            raise ScenarioError(f"{fmu_dir}/{unit}.fmu has no {', '.join(missing)}: it was not built "
                                f"from this ringfmu (ringfmu build)")
    settings = unit_settings(path, data.get("units", {}), listed, known, derived)
    starts = {u: {**derived.get(u, {}), **settings.get(u, {})} for u in listed}
    engine = desc["engine"]
    name = data.get("name", path.stem)
    sources = [path] + ([path.parent / data["ring_pack"]] if "ring_pack" in data else [])
    return Scenario(name=text(name, f"{path}: name"), path=path, speed=engine["speed"],
                    units=coupling_order(listed, connections), start_values=starts,
                    connections=connections, report=wiring.REPORT, fmu_files=files,
                    displacement=math.pi / 4 * engine["bore"] ** 2 * engine["stroke"],
                    digest=hashlib.sha256(b"".join(p.read_bytes() for p in sources)).hexdigest(),
                    **_run(path, data.get("run", {}), listed))


def load_built(path, fmu_dir="fmus") -> Scenario:
    """:func:`load` after building the FMUs in ``fmu_dir`` that are missing or stale."""
    from ..fmi.build import ensure_built

    ensure_built(fmu_dir)
    return load(path, fmu_dir)
