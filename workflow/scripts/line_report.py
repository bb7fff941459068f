"""Rule line_report: a line's report (report.html: counts, figures, one sortable row per
bridge linking to the bridge's own report), trainbridge.eurocode.htmlreport."""

import shlex
from pathlib import Path

from _helpers import run

from trainbridge.eurocode.htmlreport import write_line_report
from trainbridge.eurocode.line import read_line


def main(smk) -> None:
    line = read_line(smk.input.line, quiet=True)
    figures = {Path(f).stem: f for f in smk.input.figures}
    config = shlex.quote(f'lines=["{line.path}"]')
    command = (
        f"trainbridge screen {shlex.quote(line.path)} --out-dir DIR  (or, in the repository: "
        f"snakemake --cores 2 lines --config {config} results=DIR/)"
    )
    print(f"-> {write_line_report(line, Path(smk.input.summary).parent, figures, command)}")


run(main, snakemake)  # noqa: F821
