"""`python -m trainbridge` runs the command line."""

from trainbridge.cli import entry

entry()
