"""Fixed-step Gauss-Seidel co-simulation of the units through FMI (fmpy low-level API).

The master reaches the units only through FMI calls, so whatever it does a third-party
co-simulation tool could do as well.  The communication step is a fixed crank angle.
"""
from __future__ import annotations

import shutil
import tempfile
from dataclasses import dataclass

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from tqdm import tqdm

from ..fmi.build import ensure_built
from .scenario import Scenario


@dataclass
class Unit:
    """One instantiated FMU and the value references the master uses."""

    name: str
    fmu: FMU2Slave
    variables: dict  # name -> fmpy ScalarVariable
    outputs: list  # output names, in value-reference order
    out_vrs: list


def _set(fmu: FMU2Slave, var, value):
    setter = {"Real": fmu.setReal, "Integer": fmu.setInteger, "Boolean": fmu.setBoolean,
              "String": fmu.setString}[var.type]
    setter([var.valueReference], [value])


def _open(name, path, workdir, start_values) -> Unit:
    md = read_model_description(path)
    unzipped = extract(path, unzipdir=f"{workdir}/{name}")
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    fmu.instantiate(loggingOn=False, callbacks=None)
    fmu.setupExperiment(startTime=0.0)
    variables = {v.name: v for v in md.modelVariables}
    for key, value in start_values.items():
        _set(fmu, variables[key], value)
    fmu.enterInitializationMode()  # left in initialization mode: run() sets coupled inputs first
    outs = [v for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    return Unit(name, fmu, variables, [v.name for v in outs], [v.valueReference for v in outs])


def run(scenario: Scenario, fmu_dir="fmus", cycles=None, progress=True):
    """Step the scenario's units for ``cycles`` engine cycles.

    Returns
    -------
    dict
        ``time`` [s] and one array per ``Unit.output`` (SI), plus ``units``: name -> unit.
    """
    cycles = scenario.cycles if cycles is None else cycles
    paths = ensure_built(fmu_dir, scenario.units)
    h = np.radians(scenario.step_deg) / scenario.speed
    n_steps = int(round(cycles * 720.0 / scenario.step_deg))
    workdir = tempfile.mkdtemp(prefix="ringfmu_run_")
    units = []
    try:
        for name in scenario.units:
            units.append(_open(name, str(paths[name]), workdir, scenario.start_values[name]))
        by_name = {u.name: u for u in units}
        links = [(by_name[s], so, by_name[d], by_name[d].variables[di].valueReference)
                 for s, so, d, di in scenario.connections if s in by_name and d in by_name]
        columns = {"time": np.empty(n_steps + 1)}
        unit_of = {"time": "s"}
        for u in units:
            for name in u.outputs:
                columns[f"{u.name}.{name}"] = np.empty(n_steps + 1)
                unit_of[f"{u.name}.{name}"] = u.variables[name].unit or "1"
        latest = {}

        def read(unit):
            for name, value in zip(unit.outputs, unit.fmu.getReal(unit.out_vrs)):
                latest[(unit.name, name)] = value

        def push_inputs(unit):
            # a unit later in the order has no value yet at initialization: the input
            # keeps its start value until then
            for src, out, dst, vr in links:
                if dst is unit and (src.name, out) in latest:
                    unit.fmu.setReal([vr], [latest[(src.name, out)]])

        def record(k, t):
            columns["time"][k] = t
            for (unit, name), value in latest.items():
                columns[f"{unit}.{name}"][k] = value

        for u in units:  # initialization in coupling order: inputs from the units before
            push_inputs(u)
            u.fmu.exitInitializationMode()
            read(u)
        record(0, 0.0)
        steps_per_cycle = int(round(720.0 / scenario.step_deg))
        bar = tqdm(total=cycles, unit="cycle", disable=not progress, desc=scenario.path.stem)
        for k in range(1, n_steps + 1):
            t = (k - 1) * h
            for u in units:  # Gauss-Seidel: each unit sees what the previous ones just computed
                push_inputs(u)
                u.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
                read(u)
            record(k, k * h)
            if k % steps_per_cycle == 0:
                bar.update(1)
                bar.set_postfix(t=f"{k * h:.3f} s")
        bar.close()
        for u in units:
            u.fmu.terminate()
    finally:
        for u in units:
            u.fmu.freeInstance()
        shutil.rmtree(workdir, ignore_errors=True)
    return {"columns": columns, "units": unit_of}
