"""One exception type for bad user input, so the CLI can print one clear line."""

from __future__ import annotations


class InputError(ValueError):
    """Bad input (parameter, CLI option or data file); the message names the field."""


class SimulationError(RuntimeError):
    """A simulation that went wrong (its state became non-finite or grew without bound);
    the message names the load model, the time step and the time. Nothing is written."""


class OutputError(OSError):
    """An output file could not be written (disk full, file-size limit, read-only folder);
    no partial file is left behind."""


class DamagedResultError(InputError):
    """A results file that cannot be read (truncated, corrupted, incomplete); the message
    names the file and how to recover."""
