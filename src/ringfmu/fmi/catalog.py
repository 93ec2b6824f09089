"""The units ringfmu ships, by model identifier."""
from .slaves.crank_kinematics import CrankKinematics
from .slaves.engine_cycle import EngineCycle

UNITS = {cls.__name__: cls for cls in (CrankKinematics, EngineCycle)}
