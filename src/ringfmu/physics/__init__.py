"""Pure numpy/scipy physics models, SI units, no FMI and no I/O (docs/DESIGN.md layers)."""
