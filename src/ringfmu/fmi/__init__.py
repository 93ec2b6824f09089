"""FMI layer: slave base, unit interfaces, modelDescription generation and FMU build."""
