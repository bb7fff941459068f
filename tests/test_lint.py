"""Static checks of the workflow: snakefmt formatting and `snakemake --lint`."""

import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
ALLOWED = "Specify a conda environment or container for each rule."


def test_snakemake_lint_only_asks_for_conda_or_container():
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "--lint", "--nolock"],
        cwd=REPO, capture_output=True, text=True, timeout=300, check=False,
    )  # fmt: skip
    text = proc.stdout + proc.stderr
    lints = [line.strip()[2:] for line in text.splitlines() if line.startswith("    * ")]
    assert lints, text[-2000:]  # the linter ran and found the conda advice at least
    assert all(lint.startswith(ALLOWED) for lint in lints), lints


def test_snakefmt_clean():
    files = ["Snakefile", *map(str, sorted((REPO / "workflow/rules").glob("*.smk")))]
    proc = subprocess.run(
        [sys.executable, "-m", "snakefmt", "--check", *files],
        cwd=REPO, capture_output=True, text=True, timeout=120, check=False,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
