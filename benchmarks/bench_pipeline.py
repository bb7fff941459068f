"""Where the time of one workflow job and of a whole run goes (prints numbers; not a test).

    python benchmarks/bench_pipeline.py [--full] [--kernel auto|c|numba]

Per job (one `trainbridge simulate` process, 4 models at alpha = 1): the whole process,
and inside it the interpreter start, each import, the first simulation (kernel load),
the simulations, the NetCDF write. Per run: Snakemake's start-up (import), `snakemake -n`
(parse + DAG), and, with --full, in a scratch copy of the repository: the `paper` target,
the no-op rerun, then the rest of the default target, the no-op rerun, and the size of
results/. The machine is noisy: medians of a few runs, no assertions.
"""

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from fault_campaign import copy_repo

REPO = Path(__file__).resolve().parents[1]
PY = sys.executable

IN_PROCESS = """
import time
t0 = time.perf_counter()
import numpy
t1 = time.perf_counter()
import trainbridge.cli
t2 = time.perf_counter()
from trainbridge.io import stack_records, write_record
from trainbridge.parameters import SimulationParameters
from trainbridge.simulation import run_record
from trainbridge.integrator import kernel_name
t3 = time.perf_counter()
run_record(SimulationParameters(model="moving", alpha=0.5))
t4 = time.perf_counter()
recs = [run_record(SimulationParameters(model=m, alpha=1.0)) for m in ("moving", "a", "b", "c")]
t5 = time.perf_counter()
import netCDF4
t6 = time.perf_counter()
write_record(stack_records(recs), "{out}")
t7 = time.perf_counter()
print(kernel_name(), t1 - t0, t2 - t1, t3 - t2, t4 - t3, t5 - t4, t6 - t5, t7 - t6)
"""


def wall(cmd: list[str], cwd: Path = REPO, repeat: int = 3, env=None) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run(cmd, cwd=cwd, check=True, capture_output=True, env=env)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def row(label: str, seconds: float, unit: str = "s") -> None:
    print(f"  {label:<44} {seconds:8.3f} {unit}")


def per_job(env: dict[str, str]) -> None:
    print(f"one job (TRAINBRIDGE_KERNEL={env.get('TRAINBRIDGE_KERNEL', 'auto')}):")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "p.nc"
        row("python -c pass (interpreter)", wall([PY, "-c", "pass"], env=env))
        cli = [PY, "-m", "trainbridge", "simulate", "--alpha", "1", "--out", str(out)]
        for models in ("moving,a,b,c", "moving,c"):
            row(f"whole process, models {models}", wall([*cli, "--model", models], env=env))
        runs = []
        for _ in range(3):
            proc = subprocess.run([PY, "-c", IN_PROCESS.format(out=out)], capture_output=True,
                                  text=True, check=True, env=env)  # fmt: skip
            runs.append(proc.stdout.split())
        kernel = runs[0][0]
        values = [statistics.median(float(r[i]) for r in runs) for i in range(1, 8)]
        names = ["import numpy", "import trainbridge.cli (yaml, core)", "import the core",
                 f"first simulation (loads the {kernel} kernel)", "4 simulations",
                 "import netCDF4", "stack + NetCDF write"]  # fmt: skip
        for name, value in zip(names, values, strict=True):
            row(name, value)


def per_run(full: bool) -> None:
    print("per run:")
    row("import snakemake (start-up)", wall([PY, "-c", "import snakemake.cli"]))
    row("snakemake -n (parse + DAG, default target)",
        wall([PY, "-m", "snakemake", "--dry-run", "--nolock"], repeat=1))  # fmt: skip
    if not full:
        return
    with tempfile.TemporaryDirectory() as tmp:
        root = copy_repo(Path(tmp))
        env = {**os.environ, "PYTHONPATH": str(root / "src")}
        run = [PY, "-m", "snakemake", "--cores", "2"]
        for target in (["paper"], []):
            t0 = time.perf_counter()
            subprocess.run([*run, *target], cwd=root, check=True, capture_output=True, env=env)
            label = "paper target, clean" if target else "default target, after paper"
            row(label, time.perf_counter() - t0)
            row(f"no-op rerun ({target[0] if target else 'default'})",
                wall([*run, *target], cwd=root, repeat=3, env=env))  # fmt: skip
        size = sum(p.stat().st_size for p in (root / "results").rglob("*") if p.is_file())
        n_points = len(list((root / "results/points").glob("*.nc")))
        row(f"results/ ({n_points} point files)", size / 1e6, "MB")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--full", action="store_true", help="also time the paper and default runs")
    ap.add_argument("--kernel", default="auto", choices=("auto", "c", "numba"))
    args = ap.parse_args()
    per_job({**os.environ, "TRAINBRIDGE_KERNEL": args.kernel})
    per_run(args.full)


if __name__ == "__main__":
    main()
