"""Master layer: scenarios, co-simulation of the FMUs through FMI (fmpy), results."""
