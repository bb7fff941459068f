"""One exception type for bad user input, so the CLI can print one clear line."""

from __future__ import annotations


class InputError(ValueError):
    """Bad input (parameter, CLI option or data file); the message names the field."""
