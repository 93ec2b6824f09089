"""The FMI interface's SI units: the package-wide table in ``ringfmu.units`` (the build
copies it into every FMU beside this layer)."""
from ..units import UNITS, Unit, to_si  # noqa: F401
