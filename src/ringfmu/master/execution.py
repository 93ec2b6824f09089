"""The execution (libcosim's term): the instantiated FMUs, their links, and the FMI calls
that move values between them.  It knows a unit only from its modelDescription.xml."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave

from .unpacked import unpacked


@dataclass
class Unit:
    """One instantiated FMU and the value references the master uses."""

    name: str
    fmu: FMU2Slave
    variables: dict  # name -> fmpy ScalarVariable
    outputs: list  # output names, in value-reference order
    out_vrs: list
    time: float = 0.0  # the unit's own communication time (frozen during replay)
    pooled: bool = False  # the instance belongs to a pool and outlives the run

    @property
    def keys(self):
        return [(self.name, o) for o in self.outputs]


def _set(fmu: FMU2Slave, var, value):
    setter = {"Real": fmu.setReal, "Integer": fmu.setInteger, "Boolean": fmu.setBoolean,
              "String": fmu.setString}[var.type]
    setter([var.valueReference], [value])


def _open(name, path, start_values) -> Unit:
    md = read_model_description(path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unpacked(path),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    fmu.instantiate(loggingOn=False, callbacks=None)
    fmu.setupExperiment(startTime=0.0)
    return prepare(name, md, fmu, start_values)


def prepare(name, md, fmu: FMU2Slave, start_values) -> Unit:
    """An instantiated FMU after setupExperiment: start values set, left in
    initialization mode (run() sets the coupled inputs first)."""
    variables = {v.name: v for v in md.modelVariables}
    for key, value in start_values.items():
        _set(fmu, variables[key], value)
    fmu.enterInitializationMode()
    outs = [v for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    return Unit(name, fmu, variables, [v.name for v in outs], [v.valueReference for v in outs])


def fmu_paths(fmu_dir, units, given=None) -> dict:
    """Unit -> its FMU: ``given[unit]``, else ``fmu_dir/<unit>.fmu`` (building them is the
    caller's job: ringfmu build)."""
    given = given or {}
    paths = {u: Path(given[u]) if u in given else Path(fmu_dir) / f"{u}.fmu" for u in units}
    missing = [str(p) for p in paths.values() if not p.is_file()]
    if missing:
        raise FileNotFoundError(f"no FMU {', '.join(missing)}; build the units first (ringfmu build)")
    return paths


class Execution:
    """Units in coupling order and their links; the values they exchange live in the
    master's state (``arrays``: unit -> its Real outputs, ``latest``: (unit, output) ->
    value), which :attr:`state` names (it is replaced when a run is restored)."""

    def __init__(self, units: list, connections, driver_keys: dict | None = None):
        self.units = units
        by_name = {u.name: u for u in units}
        self.links = [(by_name[s], so, by_name[d], by_name[d].variables[di].valueReference)
                      for s, so, d, di in connections if s in by_name and d in by_name]
        # per unit: the (source, output) keys and value references of its coupled inputs
        self.inputs = {u.name: [((s.name, o), vr) for s, o, d, vr in self.links if d is u]
                       for u in units}
        self.keys = {u.name: u.keys for u in units}
        if driver_keys:  # units replayed from a recording feed the units they are linked to
            for s, so, d, di in connections:
                if s in driver_keys and s not in by_name and d in by_name:
                    self.inputs[d].append(((s, so), by_name[d].variables[di].valueReference))
            self.keys.update({name: [(name, o) for o in outs] for name, outs in driver_keys.items()})
        self.index = {k: i for keys in self.keys.values() for i, k in enumerate(keys)}
        self.state = None

    def read(self, unit):
        values = unit.fmu.getReal(unit.out_vrs)
        self.state.arrays[unit.name] = np.asarray(values, dtype=float)
        self.state.latest.update(zip(self.keys[unit.name], values))

    def push(self, unit, values, fallback=None):
        # one setReal per unit; a unit later in the order has no value yet at
        # initialization: the input keeps its start value until then
        if fallback is None:
            pairs = [(vr, values[key]) for key, vr in self.inputs[unit.name] if key in values]
        else:  # values first, else the fallback's
            pairs = [(vr, values[key] if key in values else fallback[key])
                     for key, vr in self.inputs[unit.name] if key in values or key in fallback]
        if pairs:
            unit.fmu.setReal([vr for vr, _ in pairs], [v for _, v in pairs])

    def apply(self, snapshot):
        """Outputs of units not stepped now (replayed or driven): unit -> array."""
        for name, values in snapshot.items():
            self.state.arrays[name] = values
            self.state.latest.update(zip(self.keys[name], values))

    def step(self, unit, h):
        unit.fmu.doStep(currentCommunicationPoint=unit.time, communicationStepSize=h)
        unit.time += h
        self.read(unit)

    def initialize(self):
        for u in self.units:  # in coupling order: inputs from the units before
            self.push(u, self.state.latest)
            u.fmu.exitInitializationMode()
            self.read(u)

    def fmu_states(self) -> dict:
        """unit -> (its serialized FMU state, its time)."""
        out = {}
        for u in self.units:
            s = u.fmu.getFMUstate()
            out[u.name] = (bytes(u.fmu.serializeFMUstate(s)), u.time)
            u.fmu.freeFMUstate(s)
        return out

    def set_fmu_states(self, states: dict):
        for u in self.units:
            blob, u.time = states[u.name]
            s = u.fmu.deSerializeFMUstate(blob)
            u.fmu.setFMUstate(s)
            u.fmu.freeFMUstate(s)

    def close(self):
        for u in self.units:
            if not u.pooled:
                u.fmu.freeInstance()
