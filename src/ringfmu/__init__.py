"""ringfmu: piston ring pack mechanisms as FMI 2.0 co-simulation units.

Layers (docs/DESIGN.md): ``physics`` (pure numpy/scipy) <- ``fmi`` (thin slaves, build)
<- ``master`` (fmpy co-simulation).  Inside ``physics`` and ``fmi`` every import of
the package is relative, so that a built FMU can carry them under a private name.
"""
import sys
from pathlib import Path

__version__ = "0.1.0"


def _shipped(name: str) -> Path:
    """The top-level folder ``name`` of a source checkout (or an editable install), else
    the copy a wheel installs under ``<prefix>/share/ringfmu/`` (pyproject data-files)."""
    here = Path(__file__).resolve().parents[2] / name
    return here if here.is_dir() else Path(sys.prefix) / "share" / "ringfmu" / name


#: trained models (weights an FMU ships in its resources) and the shipped scenarios
MODELS = _shipped("models")
SCENARIOS = _shipped("scenarios")
