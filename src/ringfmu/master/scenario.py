"""A run of a system: its units, couplings, start values and run settings, as the master
steps it.  Built from a scenario file by ``ringfmu.system.scenario.load`` and from an
.ssp by :func:`from_ssp`; the master learns nothing here about what the units are.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

from .ordering import coupling_order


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
    connections: tuple = ()
    #: long-run settings (see master.cosim): units stepped at slow_step_deg, replay of the
    #: fast units' periodic cycle, its tolerance and how often it is checked [cycles]
    slow_units: tuple = ()
    slow_step_deg: float = 0.0  # 0: the step of the fast units
    replay: bool = False
    periodic_tol: float = 1e-3
    check_every: int = 50
    #: fixed-point iteration of the feedback loop per step (1 = explicit, one step lag)
    iterations: int = 1
    iteration_tol: float = 1e-6
    #: what a cycle row reports (master.results.cycle_table): LOC sources, columns, balances
    report: dict = field(default_factory=dict)
    displacement: float = 0.0  # swept volume of the cylinder [m^3], for g/kWh
    #: FMU files of units that are not in the FMU folder (e.g. FMUs not built by ringfmu)
    fmu_files: dict = field(default_factory=dict)
    #: digest of what the scenario was read from (a saved run belongs to it)
    digest: str = ""

    def __post_init__(self):
        if not self.slow_step_deg:
            self.slow_step_deg = self.step_deg

    def subsystem(self, units, **changes) -> "Scenario":
        """The same scenario with only ``units`` (their start values kept) and ``changes``;
        a new ``step_deg`` without ``slow_step_deg`` steps the slow units with it."""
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
