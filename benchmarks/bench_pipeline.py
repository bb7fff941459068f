"""Where the time of one workflow job goes, and (with --full) the whole default run.

    python benchmarks/bench_pipeline.py [--full]

Prints: interpreter start, imports, the cached kernel's first call, the simulations and
the NetCDF write of one point; `snakemake --dry-run` (DAG) time; with --full, a clean
`snakemake --cores 2` of config/config.yaml in a scratch copy, the no-op rerun and the size
of results/. Numbers, not assertions: the machine is noisy.
"""

import argparse
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PY = sys.executable


def wall(cmd: list[str], cwd: Path = REPO, repeat: int = 3) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run(cmd, cwd=cwd, check=True, capture_output=True)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


IN_PROCESS = """
import time
t0 = time.perf_counter()
import numpy, xarray, numba
t1 = time.perf_counter()
from trainbridge.simulation import SimulationParameters, run
from trainbridge.io import stack_models, write_netcdf
t2 = time.perf_counter()
run(SimulationParameters(model="moving", alpha=0.5))
t3 = time.perf_counter()
ds = [run(SimulationParameters(model=m, alpha=1.0)) for m in ("moving", "a", "b", "c")]
t4 = time.perf_counter()
write_netcdf(stack_models(ds), "{out}")
t5 = time.perf_counter()
print(t1 - t0, t2 - t1, t3 - t2, t4 - t3, t5 - t4)
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--full", action="store_true", help="also time the full default run")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "p.nc"
        print(f"python -c pass                         {wall([PY, '-c', 'pass']):7.3f} s")
        cli = [PY, "-m", "trainbridge", "simulate", "--alpha", "1", "--out", str(out)]
        for models in ("moving,a,b,c", "moving,c"):
            t = wall([*cli, "--model", models])
            print(f"job: models {models:<13} alpha = 1     {t:7.3f} s")
        proc = subprocess.run([PY, "-c", IN_PROCESS.format(out=out)], capture_output=True,
                              text=True, check=True)  # fmt: skip
        names = ["numpy+xarray+numba import", "trainbridge import", "first call (kernel load)",
                 "4 simulations", "stack + NetCDF write"]  # fmt: skip
        for name, value in zip(names, map(float, proc.stdout.split()), strict=True):
            print(f"  {name:<36} {value:7.3f} s")
    print(f"snakemake --dry-run (parse + DAG)      "
          f"{wall([PY, '-m', 'snakemake', '--dry-run', '--nolock'], repeat=1):7.3f} s")  # fmt: skip
    if not args.full:
        return
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        for name in ("Snakefile", "workflow", "config", "CITATION.cff"):
            src = REPO / name
            (shutil.copytree if src.is_dir() else shutil.copy2)(src, root / name)
        (root / "profiles").symlink_to("workflow/profiles")
        run = [PY, "-m", "snakemake", "--cores", "2"]
        t0 = time.perf_counter()
        subprocess.run(run, cwd=root, check=True, capture_output=True)
        full = time.perf_counter() - t0
        noop = wall(run, cwd=root, repeat=1)
        size = sum(p.stat().st_size for p in (root / "results").rglob("*") if p.is_file())
        n_points = len(list((root / "results/points").glob("*.nc")))
        print(f"full run, {n_points} point jobs           {full:7.1f} s")
        print(f"no-op rerun                            {noop:7.2f} s")
        print(f"results/ size                          {size / 1e6:7.1f} MB")


if __name__ == "__main__":
    main()
