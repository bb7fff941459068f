"""Package version: the one place it is written (pyproject.toml reads it from here).

A plain constant, not importlib.metadata: reading the installed metadata costs ~50 ms at
every import, and every workflow job imports the package.
"""

from __future__ import annotations

__version__ = "0.1.0"
