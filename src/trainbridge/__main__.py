"""`python -m trainbridge` runs the command line."""

import sys

from trainbridge.cli import main

sys.exit(main())
