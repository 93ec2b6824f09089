"""ringfmu: piston ring pack mechanisms as FMI 2.0 co-simulation units.

Layers (DESIGN.md): ``physics`` (pure numpy/scipy) <- ``fmi`` (thin slaves, build)
<- ``master`` (fmpy co-simulation).  Inside ``physics`` and ``fmi`` every import of
the package is relative, so that a built FMU can carry them under a private name.
"""
from pathlib import Path

__version__ = "0.1.0"
#: trained models of the repository (weights an FMU ships in its resources)
MODELS = Path(__file__).resolve().parents[2] / "models"
