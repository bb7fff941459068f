"""Reading and checking the fields of a YAML data file (train, bridge)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from trainbridge.errors import InputError

_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def load_yaml(path: str | Path, what: str) -> dict[str, Any]:
    """Read a YAML mapping; missing, unreadable or malformed files raise InputError."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{what} file '{path}' not found")
    try:
        data = yaml.load(path.read_text(), Loader=_LOADER)
    except (OSError, yaml.YAMLError) as exc:
        raise InputError(f"{what} file '{path}' is not valid YAML: {exc}") from None
    if not isinstance(data, dict):
        raise InputError(f"{what} file '{path}' must hold a mapping of fields")
    return data


def positive(
    data: Mapping[str, Any], key: str, where: str, unit: str, *, allow_zero=False
) -> float:
    """Field `key` of `data` as a finite float > 0 (or >= 0), else InputError naming it."""
    if key not in data:
        raise InputError(f"{where}: field '{key}' is missing (a number in {unit})")
    value = data[key]
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError(f"{where}: field '{key}' must be a number in {unit}, got {value!r}")
    value = float(value)
    bad = not math.isfinite(value) or value < 0 or (value == 0 and not allow_zero)
    if bad:
        bound = ">= 0" if allow_zero else "> 0"
        raise InputError(f"{where}: field '{key}' must be {bound} ({unit}), got {value:g}")
    return value
