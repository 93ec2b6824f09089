"""FMU instances kept per worker process: each FMU is unpacked once per machine
(:mod:`ringfmu.master.unpacked`, which keeps its compiled kernels) and its instance
reused with fmi2Reset, so that a sweep task pays only for simulating."""
from __future__ import annotations

from fmpy import calloc, free, read_model_description
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)

from ..master import cosim
from ..master.unpacked import unpacked

_POOL: dict = {}  # FMU path -> (model description, instance)
#: the units' log messages since the last take_log() (the reason of an fmi2Error)
_LOG: list = []


def _logger(env, instance, status, category, message):
    # the ringfmu binary escapes '%' and passes the whole text as the format
    _LOG.append(f"{instance.decode()}: {message.decode(errors='replace').replace('%%', '%')}")


_CALLBACKS = fmi2CallbackFunctions()
_CALLBACKS.logger = fmi2CallbackLoggerTYPE(_logger)
_CALLBACKS.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
_CALLBACKS.freeMemory = fmi2CallbackFreeMemoryTYPE(free)


def take_log() -> list:
    """The messages logged since the last call."""
    out = _LOG[:]
    _LOG.clear()
    return out


def opener(name, path, start_values) -> cosim.Unit:
    """:func:`ringfmu.master.cosim` opener that takes the instance from the pool."""
    if path not in _POOL:
        md = read_model_description(path)
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=unpacked(path),
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        fmu.instantiate(loggingOn=False, callbacks=_CALLBACKS)
        _POOL[path] = (md, fmu)
    else:
        md, fmu = _POOL[path]
        fmu.reset()
    fmu.setupExperiment(startTime=0.0)
    unit = cosim.prepare(name, md, fmu, start_values)
    unit.pooled = True
    return unit

