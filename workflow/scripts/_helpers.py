"""What every `script:` job of the workflow shares: its log and its entry point.

Each script is a thin entry point: it calls `run(main)`, which sends the job's stdout and
stderr to its `log:` file and hands `main` the `snakemake` object. The work itself lives in
the trainbridge package (trainbridge.aggregate, .tables, .plots, .eurocode, .interaction).
"""

import sys
import traceback
from collections.abc import Callable
from typing import Any


def run(main: Callable[[Any], None], smk: Any) -> None:
    """Call main(smk) with stdout and stderr going to the job's log file; an error's
    traceback is written there too (Snakemake points at the log) before it is raised."""
    with open(smk.log[0], "w") as log:
        sys.stdout = sys.stderr = log
        try:
            main(smk)
        except BaseException:
            traceback.print_exc(file=log)
            raise
        finally:
            log.flush()
            sys.stdout, sys.stderr = sys.__stdout__, sys.__stderr__
