"""Helpers of the end-to-end tests: a scratch copy of the repo and Snakemake runs in it."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
TEST_CONFIG = "config/test/config.yaml"


def _copy_repo(dest: Path) -> Path:
    for name in ("Snakefile", "workflow", "config", "src", "CITATION.cff"):
        src = REPO / name
        if src.is_dir():
            shutil.copytree(src, dest / name, symlinks=True,
                            ignore=shutil.ignore_patterns("*.egg-info", "__pycache__"))  # fmt: skip
        else:
            shutil.copy2(src, dest / name)
    (dest / "profiles").symlink_to("workflow/profiles")
    return dest


def _env(root: Path) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(root / "src")
    return env


def smk(root: Path, *args: str, config: str | None = TEST_CONFIG, timeout: float = 600,
        check: bool = True) -> subprocess.CompletedProcess:  # fmt: skip
    cmd = [*SNAKEMAKE, *args, "--cores", "2"]  # targets first: --configfile takes many
    if config:
        cmd += ["--configfile", config]
    proc = subprocess.run(cmd, cwd=root, env=_env(root), capture_output=True,
                          text=True, timeout=timeout, check=False)  # fmt: skip
    if check and proc.returncode != 0:
        raise AssertionError(
            f"snakemake {args} failed:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
        )
    return proc
