"""The units' slave objects behind fmpy's FMU2Slave calls: the in-process reference of
the master (same code and coupling, no FMI binary, no ctypes)."""
from fmpy import read_model_description

from ringfmu.fmi.catalog import UNITS
from ringfmu.master.cosim import Unit


class SlaveAsFMU:
    """The FMU2Slave methods the master calls, on a RingSlave instance."""

    def __init__(self, name):
        self.slave = UNITS[name](instance_name=name, resources=None)

    def setReal(self, vrs, values):
        self.slave.set_real(list(vrs), list(values))

    def setInteger(self, vrs, values):
        self.slave.set_integer(list(vrs), list(values))

    def setBoolean(self, vrs, values):
        self.slave.set_boolean(list(vrs), list(values))

    def setString(self, vrs, values):
        self.slave.set_string(list(vrs), list(values))

    def getReal(self, vrs):
        return self.slave.get_real(list(vrs))

    def doStep(self, currentCommunicationPoint, communicationStepSize):
        self.slave.do_step(currentCommunicationPoint, communicationStepSize)

    def exitInitializationMode(self):
        self.slave.exit_initialization_mode()

    def terminate(self):
        self.slave.terminate()

    def freeInstance(self):
        pass


def open_in_process(name, path, start_values) -> Unit:
    """What cosim._open does, with the slave object in place of the FMU binary."""
    md = read_model_description(path)
    fmu = SlaveAsFMU(name)
    fmu.slave.setup_experiment(0.0)
    variables = {v.name: v for v in md.modelVariables}
    setters = {"Real": fmu.setReal, "Integer": fmu.setInteger, "Boolean": fmu.setBoolean,
               "String": fmu.setString}
    for key, value in start_values.items():
        setters[variables[key].type]([variables[key].valueReference], [value])
    fmu.slave.enter_initialization_mode()
    outs = [v for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    return Unit(name, fmu, variables, [v.name for v in outs], [v.valueReference for v in outs])
