"""Engine scenarios (TOML): geometry, operating point, boundary mode, run settings.

Values are SI numbers or strings "number display-unit" ("95.4 mm", "2000 rpm"); the
unit of each is the FMU variable's.  ``[engine]`` entries go to every unit that has a
parameter (or input) of that name; ``speed`` also drives the crank's ``omega`` input.
``[units.<Unit>]`` entries go to that unit only.  Relative file paths are taken from
the scenario's folder.
"""
from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from ..fmi.catalog import UNITS
from ..fmi.si_units import to_si
from .ordering import coupling_order

#: scenario name -> names of the FMU variables it sets
ENGINE_ALIASES = {"speed": ("speed", "omega")}
#: the units a scenario runs unless its [system] units says otherwise, in coupling order
DEFAULT_SYSTEM = ("CrankKinematics", "EngineCycle", "GasNetwork", "RingDynamics",
                  "RingLinerLubrication", "OilTransport", "LinerVaporization")
#: units that may step slower than the crank-angle step and take replayed inputs
SLOW_UNITS = ("OilTransport", "LinerVaporization")
#: the coupling of the present units: (source unit, output, target unit, input)
CONNECTIONS = (
    ("CrankKinematics", "theta", "EngineCycle", "theta"),
    ("EngineCycle", "p_cyl", "GasNetwork", "p_cyl"),
    ("EngineCycle", "T_gas", "GasNetwork", "T_cyl"),
    ("CrankKinematics", "a_p", "RingDynamics", "a_p"),
    *((("GasNetwork", f"p_{side}{i}", "RingDynamics", f"p_{side}{i}")
       for i in (1, 2, 3) for side in ("above", "below", "behind"))),
    # ring positions go back to the gas network: it uses them one step later (Gauss-Seidel)
    *((("RingDynamics", f"{q}{i}", "GasNetwork", f"{q}{i}") for i in (1, 2, 3)
       for q in ("lift", "twist"))),
    ("CrankKinematics", "x_p", "RingLinerLubrication", "x_p"),
    *((("RingDynamics", f"F_radial{i}", "RingLinerLubrication", f"F_radial{i}") for i in (1, 2, 3))),
    *((("GasNetwork", f"p_{side}{i}", "RingLinerLubrication", f"p_{side}{i}")
       for i in (1, 2, 3) for side in ("above", "below"))),
    *((("RingDynamics", f"{q}_ocr{i}", "RingLinerLubrication", f"{q}_ocr{i}") for i in (1, 2)
       for q in ("q", "clearance"))),
    # friction goes back to the ring dynamics one step later
    *((("RingLinerLubrication", f"F_fric{i}", "RingDynamics", f"F_fric{i}") for i in (1, 2, 3))),
    # the second land: gas from the network, oil the top ring scrapes down onto it
    *((("GasNetwork", q, "OilTransport", q) for q in (
        "mdot_gap1", "mdot_gap2", "mdot_lower1", "mdot_upper2", "p_crown", "p_land2", "T_gas_land2"))),
    ("CrankKinematics", "a_p", "OilTransport", "a_p"),
    ("RingDynamics", "lift2", "OilTransport", "lift2"),
    ("RingLinerLubrication", "mdot_to_land2", "OilTransport", "mdot_supply"),
    # evaporation from the exposed liner: the cylinder gas, the film the rings leave
    ("EngineCycle", "p_cyl", "LinerVaporization", "p_cyl"),
    ("EngineCycle", "T_gas", "LinerVaporization", "T_gas"),
    ("EngineCycle", "w_gas", "LinerVaporization", "w_gas"),
    ("CrankKinematics", "x_p", "LinerVaporization", "x_p"),
    *((("RingLinerLubrication", f"h_liner{k}", "LinerVaporization", f"h_liner{k}") for k in range(1, 9))),
    # the engine around the ring pack (when a scenario includes the Crankshaft): the gas
    # torque and the rings' friction set the speed the crank turns at
    ("Crankshaft", "omega", "CrankKinematics", "omega"),
    ("EngineCycle", "p_cyl", "Crankshaft", "p_cyl"),
    ("CrankKinematics", "v_p", "Crankshaft", "v_p"),
    *((("RingLinerLubrication", f"P_fric{i}", "Crankshaft", f"P_fric{i}") for i in (1, 2, 3))),
)


@dataclass
class Scenario:
    """A loaded scenario with every start value resolved to SI."""

    name: str
    path: Path
    cycles: int
    step_deg: float
    speed: float  # rad/s
    units: list = field(default_factory=list)
    start_values: dict = field(default_factory=dict)  # unit -> {variable: value}
    connections: tuple = CONNECTIONS
    #: long-run settings (see master.cosim): units stepped at slow_step_deg, replay of the
    #: fast units' periodic cycle, its tolerance and how often it is checked [cycles]
    slow_units: tuple = SLOW_UNITS
    slow_step_deg: float = 0.0  # 0: the step of the fast units
    replay: bool = False
    periodic_tol: float = 1e-3
    check_every: int = 50
    #: fixed-point iteration of the feedback loop per step (1 = explicit, one step lag)
    iterations: int = 1
    iteration_tol: float = 1e-6

    def __post_init__(self):
        if not self.slow_step_deg:
            self.slow_step_deg = self.step_deg

    @property
    def displacement(self) -> float:
        """Swept volume of the cylinder [m^3] (the crank's bore and stroke)."""
        import math

        crank = self.start_values.get("CrankKinematics", {})
        return math.pi / 4 * crank.get("bore", 0.0954) ** 2 * crank.get("stroke", 0.1049)

    def subsystem(self, units, **changes) -> "Scenario":
        """The same scenario with only ``units`` (their start values kept) and ``changes``;
        a new ``step_deg`` without ``slow_step_deg`` steps the slow units with it."""
        from dataclasses import replace

        if "step_deg" in changes:
            changes.setdefault("slow_step_deg", changes["step_deg"])
        return replace(self, units=list(units),
                       start_values={u: self.start_values.get(u, {}) for u in units}, **changes)


def from_ssp(sc: Scenario, ssp_path, parameter_set: str | None = None) -> Scenario:
    """The scenario's run settings with the units, connections and values of an .ssp
    (what the master steps is what other tools load)."""
    from dataclasses import replace

    from . import ssp

    units, connections, starts = ssp.read(ssp_path, parameter_set)
    return replace(sc, units=coupling_order(units, connections), connections=connections,
                   start_values=starts)


def _value(var, raw, base: Path):
    if var.type is float:
        return to_si(raw, var.unit or "1")
    if var.type is str and var.name.endswith("_file") and raw:
        return str((base / raw).resolve())
    return var.type(raw)


def load(path) -> Scenario:
    """Read a scenario file; raises ValueError naming any unknown unit or variable."""
    path = Path(path)
    data = tomllib.loads(path.read_text())
    run = data.get("run", {})
    engine = data.get("engine", {})
    sections = data.get("units", {})
    unknown = set(sections) - set(UNITS)
    if unknown:
        raise ValueError(f"{path}: unknown unit(s) {sorted(unknown)}; valid: {sorted(UNITS)}")
    listed = list(data.get("system", {}).get("units", DEFAULT_SYSTEM))
    unknown = set(listed) - set(UNITS)
    if unknown:
        raise ValueError(f"{path}: [system] units names unknown unit(s) {sorted(unknown)}; "
                         f"valid: {sorted(UNITS)}")
    units = coupling_order(listed, CONNECTIONS)
    starts = {u: {} for u in units}
    for unit in units:
        by_name = {v.name: v for v in UNITS[unit].interface if v.causality != "output"}
        for key, raw in engine.items():
            for target in ENGINE_ALIASES.get(key, (key,)):
                if target in by_name:
                    starts[unit][target] = _value(by_name[target], raw, path.parent)
        for key, raw in sections.get(unit, {}).items():
            if key not in by_name:
                raise ValueError(f"{path}: [units.{unit}] {key} is no parameter or input of "
                                 f"{unit}; valid: {', '.join(sorted(by_name))}")
            starts[unit][key] = _value(by_name[key], raw, path.parent)
    if "speed" not in engine:
        raise ValueError(f"{path}: [engine] speed is missing")
    speed = to_si(engine["speed"], "rad/s")
    step = to_si(run.get("step", "0.5 deg"), "deg")
    if not 0.0 < step <= 10.0:
        raise ValueError(f"{path}: [run] step = {step:g} deg is outside the valid range (0, 10] deg")
    slow_step = to_si(run.get("slow_step", f"{step} deg"), "deg")
    if not step <= slow_step <= 90.0:
        raise ValueError(f"{path}: [run] slow_step = {slow_step:g} deg is outside the valid range "
                         f"[step = {step:g}, 90] deg")
    return Scenario(name=data.get("name", path.stem), path=path, cycles=int(run.get("cycles", 2)),
                    step_deg=step, speed=speed, units=units, start_values=starts,
                    slow_units=tuple(run.get("slow_units", SLOW_UNITS)), slow_step_deg=slow_step,
                    replay=bool(run.get("replay", False)),
                    periodic_tol=float(run.get("periodic_tol", 1e-3)),
                    check_every=int(run.get("check_every", 50)),
                    iterations=int(run.get("iterations", 1)),
                    iteration_tol=float(run.get("iteration_tol", 1e-6)))
