"""One thin slave per mechanism: declared interface, validation, calls into physics."""
