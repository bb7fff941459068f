"""Wall time of one passage per load model (prints numbers; not a test).

    python benchmarks/bench_simulate.py [--repeat N]

For each model: simulate() at 150 km/h and at alpha = 1 with the defaults (median of N runs,
after one warm-up that loads the compiled kernel), the integration alone (contact table and
kernel), and microseconds per time step; on the paper's bridge and on the 2 x 20 m
continuous FE deck (config/bridges/two_span_2x20.yaml).
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from trainbridge import MODELS, SimulationParameters, assemble, simulate
from trainbridge.simulation import integrate, resolve


def _median_time(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


TWO_SPAN = Path(__file__).resolve().parents[1] / "config/bridges/two_span_2x20.yaml"


def _kernel_call(model: str, bridge=None, **speed):
    params = SimulationParameters(model=model, **speed)
    case = resolve(params, bridge=bridge)
    system = assemble(model, case.train)
    result = integrate(params, case, system)
    return (lambda: integrate(params, case, system)), result.time.size - 1


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    t0 = time.perf_counter()
    simulate("c", alpha=1.0)
    print(f"first call (import of the cached kernel or its compilation): "
          f"{time.perf_counter() - t0:.2f} s")  # fmt: skip
    header = f"{'bridge':<10}{'model':<8}{'case':<12}{'steps':>8}{'simulate [s]':>14}"
    print(header + f"{'integrate [s]':>15}{'us/step':>10}")
    cases = [("paper", None, "150 km/h", {"speed_kmh": 150.0}),
             ("paper", None, "alpha = 1", {"alpha": 1.0}),
             ("2x20 FE", TWO_SPAN, "150 km/h", {"speed_kmh": 150.0})]  # fmt: skip
    for bridge_label, bridge, label, speed in cases:
        for model in MODELS:
            full = _median_time(lambda m=model, s=speed, b=bridge: simulate(m, bridge=b, **s),
                                args.repeat)  # fmt: skip
            call, n_steps = _kernel_call(model, bridge, **speed)
            call()
            kernel = _median_time(call, args.repeat)
            print(
                f"{bridge_label:<10}{model:<8}{label:<12}{n_steps:>8}{full:>14.4f}{kernel:>15.4f}"
                f"{kernel / n_steps * 1e6:>10.2f}"
            )


if __name__ == "__main__":
    main()
