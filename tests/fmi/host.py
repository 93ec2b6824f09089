"""A small fmpy-based host for the unit tests: opens an FMU and records its log."""
from __future__ import annotations

import itertools

from fmpy import extract, read_model_description
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, calloc, free)

_count = itertools.count()


class Host:
    """One FMU instance; ``messages`` collects (status, text) from the FMU's logger."""

    def __init__(self, path, workdir):
        self.md = read_model_description(str(path))
        self.vars = {v.name: v for v in self.md.modelVariables}
        unzipped = extract(str(path), unzipdir=str(workdir / f"x{next(_count)}"))
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=unzipped,
                             modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName="test")
        self.messages = []

        def log(env, name, status, category, message):
            # ringfmu's binary passes the text as a format without arguments ('%' as '%%');
            # fmpy's formatting proxy keeps one logger per process, so it is not used here
            self.messages.append((status, message.decode().replace("%%", "%")))

        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(log)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self._cb = cb
        self.fmu.instantiate(callbacks=cb)
        self.fmu.setupExperiment(startTime=0.0)

    def vr(self, name):
        return self.vars[name].valueReference

    def set(self, **values):
        for name, value in values.items():
            v = self.vars[name]
            setter = {"Real": self.fmu.setReal, "Integer": self.fmu.setInteger,
                      "String": self.fmu.setString, "Boolean": self.fmu.setBoolean}[v.type]
            setter([v.valueReference], [value])

    def get(self, *names):
        out = []
        for name in names:
            v = self.vars[name]
            getter = {"Real": self.fmu.getReal, "Integer": self.fmu.getInteger,
                      "String": self.fmu.getString, "Boolean": self.fmu.getBoolean}[v.type]
            out.append(getter([v.valueReference])[0])
        return out if len(out) > 1 else out[0]

    def initialize(self, **values):
        self.set(**values)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        return self

    def outputs(self):
        names = [v.name for v in self.md.modelVariables if v.causality == "output"]
        return dict(zip(names, (self.get(n) for n in names)))

    def errors(self):
        return [m for s, m in self.messages if s >= 3]

    def close(self):
        self.fmu.freeInstance()
