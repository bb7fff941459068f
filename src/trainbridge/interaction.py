"""When does a bridge need interaction? Maps over (kappa, gamma), and the additional damping
that lets a moving load stand in for interaction (EN 1991-2 6.4.6.4(4), eq. 6.13).

- `map_job`, `map_point`: at one (kappa, gamma) of the paper's bridge and train, a_max,
  DAF_u and the deck maximum of vehicle models over a grid of alpha (alpha = 1 and the
  peak region 0.95-1.10; the peaks shift with interaction). The moving load depends on
  gamma only (kappa changes the suspension, not the loads): `map_job(moving=True)` is its
  one run per gamma.
- `reductions`: R = 1 - X(c) / X(moving) at alpha = 1 and at each model's own peak.
- `fit_reduction`: a closed form for R_a(kappa, gamma) a designer can use (two constants),
  and its error.
- `band_frequency`, `mass_rule`, `family_bridge`: the simply supported bridges of the
  damping study (EN 1991-2 Figure 6.10 band, a stated mass rule, Table 6.6 damping).
- `equivalent_damping`: the Delta zeta that makes the moving-load envelope peak equal the
  vehicle model's, by Brent's method on fast moving-load sweeps.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np

from trainbridge import damping as damping_rules
from trainbridge import postprocess
from trainbridge.bridge import Bridge, BridgeBase
from trainbridge.errors import InputError
from trainbridge.io import Record
from trainbridge.parameters import DEFAULT_DT, DEFAULT_FREE_TIME, SimulationParameters

if TYPE_CHECKING:
    from trainbridge.simulation import Case

#: EN 1991-2 Figure 6.10: lower and upper limits of the fundamental frequency n0 (Hz)
BANDS = ("lower", "middle")
#: Mass rule of the damping study (docs/interaction.md): m = MASS_BASE + MASS_SLOPE L (kg/m)
MASS_BASE, MASS_SLOPE = 10_000.0, 200.0
#: Table 6.6 bridge type of the damping study
DECK_TYPE = "prestressed_concrete"


def map_point(
    model: str,
    case: Case,
    alphas: Sequence[float],
    dt: float = DEFAULT_DT,
    free_time: float = DEFAULT_FREE_TIME,
) -> dict[str, np.ndarray]:
    """a_max, daf_u, a_deck_max (arrays over alphas) of `model` on a resolved case (its
    bridge, its train scaled to the point's kappa and gamma, case.speed at alpha = 1). Each
    alpha is one passage, computed as `simulate` computes it."""
    from trainbridge.envelope import Deck, newmark_sweep

    speeds_kmh = np.asarray(alphas, dtype=float) * case.speed * 3.6
    out = newmark_sweep(Deck.on(case.bridge, case.basis), case.train, speeds_kmh, model, dt,
                        free_time, threads=1)  # fmt: skip
    u_static = postprocess.static_deflection(case.basis, case.train.axle_offsets,
                                             case.train.axle_loads,
                                             float(case.bridge.outputs[0]))  # fmt: skip
    return {"a_max": out["a_max"], "daf_u": out["u_max"] / u_static,
            "a_deck_max": out["a_deck_max"], "speed": speeds_kmh / 3.6}  # fmt: skip


def reductions(moving: np.ndarray, vehicle: np.ndarray, alphas: np.ndarray) -> tuple[float, float]:
    """(R at alpha = 1, R at the peaks) = 1 - vehicle / moving, the peaks being each model's
    own maximum over `alphas` (arrays over alphas)."""
    at_one = int(np.argmin(np.abs(np.asarray(alphas) - 1.0)))
    if abs(alphas[at_one] - 1.0) > 1e-9:
        raise InputError("the alpha grid of a map must hold alpha = 1")
    return (1.0 - vehicle[at_one] / moving[at_one],
            1.0 - float(np.max(vehicle)) / float(np.max(moving)))  # fmt: skip


def reduction_model(kappa, gamma, c1: float, c3: float):
    """R_a ~ c1 gamma kappa^2 / sqrt((1 - kappa^2)^2 + (c3 kappa)^2).

    Linear in the mass ratio gamma (the map is, within its error); in kappa the shape of a
    tuned absorber's effect: nothing for a soft suspension (kappa -> 0, the car body rides
    as a moving load), most near tuning (kappa ~ 1, widened by c3), a plateau for a stiff
    one (the vehicle moves with the deck and adds mass)."""
    kappa, gamma = np.asarray(kappa, dtype=float), np.asarray(gamma, dtype=float)
    return c1 * gamma * kappa**2 / np.sqrt((1.0 - kappa**2) ** 2 + (c3 * kappa) ** 2)


def fit_reduction(kappa: np.ndarray, gamma: np.ndarray, r: np.ndarray) -> dict[str, float]:
    """Least-squares fit of `reduction_model` to R(kappa, gamma) (fractions): the constants,
    the largest and the r.m.s. error over the points (fractions, absolute)."""
    from scipy.optimize import least_squares

    kappa, gamma, r = (np.asarray(a, dtype=float).ravel() for a in (kappa, gamma, r))
    ok = np.isfinite(r)

    def residual(c):
        return reduction_model(kappa[ok], gamma[ok], *c) - r[ok]

    fit = least_squares(residual, x0=[0.1, 1.0], bounds=([0, 0.05], [10, 10]))
    err = residual(fit.x)
    return {"c1": float(fit.x[0]), "c3": float(fit.x[1]),
            "max_error": float(np.abs(err).max()),
            "rms_error": float(np.sqrt(np.mean(err**2)))}  # fmt: skip


# --- the damping study


def band_frequency(span: float, band: str) -> float:
    """EN 1991-2 Figure 6.10: n0 (Hz) of a span L (m) at the 'lower' limit (80 / L for
    4-20 m, 23.58 L^-0.592 for 20-100 m) or the 'middle' of the band, halfway to the upper
    limit 94.76 L^-0.748."""
    if not 4.0 <= span <= 100.0:
        raise InputError(f"span {span:g} m is outside EN 1991-2 Figure 6.10 (4 to 100 m)")
    lower = 80.0 / span if span <= 20.0 else 23.58 * span**-0.592
    if band == "lower":
        return lower
    if band == "middle":
        return 0.5 * (lower + 94.76 * span**-0.748)
    raise InputError(f"band must be one of {', '.join(BANDS)}, got {band!r}")


def mass_rule(span: float) -> float:
    """Mass per length (kg/m) of the damping study's bridges: 10 t/m + 0.2 t/m per metre of
    span (a single-track ballasted deck: 11 t/m at 5 m, 18 t/m at 40 m; docs/interaction.md)."""
    return MASS_BASE + MASS_SLOPE * span


def family_bridge(span: float, band: str, extra_damping: float = 0.0) -> Bridge:
    """The simply supported span L of the damping study: n0 from the Figure 6.10 band, m
    from `mass_rule`, EI = m (2 L^2 n0 / pi)^2, Table 6.6 damping (+ extra_damping)."""
    n0, m = band_frequency(span, band), mass_rule(span)
    zeta = damping_rules.table_6_6(DECK_TYPE, span) + extra_damping
    ei = m * (2 * span**2 * n0 / math.pi) ** 2
    return Bridge(length=span, mass_per_length=m, bending_stiffness=ei, damping_ratio=zeta,
                  name=f"L{span:g}-{band}")  # fmt: skip


def study_dt(bridge: BridgeBase) -> float:
    """Time step (s) of the damping study: 1 ms, or ten steps per period of the highest
    frequency the filter keeps for stiff short spans."""
    return min(DEFAULT_DT, 0.1 / bridge.cutoff_frequency)


def equivalent_damping(
    peak_of: Callable[[float], float],
    target: float,
    zeta: float,
    tol: float = 1e-4,
    upper: float = 0.3,
) -> float:
    """Delta zeta such that peak_of(Delta zeta) (the moving-load envelope peak with damping
    zeta + Delta zeta) equals `target` (the vehicle model's peak), to `tol` relative.

    0 where the peak already matches at no added damping; negative where interaction raises
    the peak (down to -zeta); NaN if no damping in [-zeta, upper] reaches the target."""
    from scipy.optimize import brentq

    def f(dz: float) -> float:
        return peak_of(dz) / target - 1.0

    f0 = f(0.0)
    if abs(f0) <= tol:
        return 0.0
    lo, hi = (0.0, upper) if f0 > 0 else (-zeta + 1e-6, 0.0)
    if np.sign(f(lo)) == np.sign(f(hi)):
        return math.nan
    return float(brentq(f, lo, hi, xtol=1e-7, rtol=1e-6))


# --- the workflow's jobs (one NetCDF file each)


def map_job(
    kappa: float | None,
    gamma: float | None,
    alphas: Sequence[float],
    *,
    moving: bool = False,
    zeta: float | None = None,
    train=None,
    bridge=None,
    dt: float = DEFAULT_DT,
    free_time: float = DEFAULT_FREE_TIME,
    n_modes: int | None = None,
) -> Record:
    """One point of the interaction map at (kappa, gamma) (None keeps the train's own):
    vehicle model c over `alphas` and model a at alpha = 1 (or, with moving=True, the moving
    load over `alphas`: it depends on gamma only). Variables on (model, alpha): a_max, daf_u,
    a_deck_max (NaN where not run)."""
    from trainbridge.io import _var
    from trainbridge.simulation import resolve
    from trainbridge.version import __version__

    alphas = np.asarray(sorted(alphas), dtype=float)
    runs = {"moving": alphas} if moving else {"a": np.array([1.0]), "c": alphas}
    if not np.any(np.isclose(alphas, 1.0, rtol=0, atol=1e-9)):
        raise InputError("the alpha grid of a map must hold alpha = 1")
    params = SimulationParameters(model="moving", alpha=1.0, kappa=kappa, gamma=gamma,
                                  zeta=zeta, dt=dt, free_time=free_time,
                                  n_modes=n_modes)  # fmt: skip
    case = resolve(params, train, bridge)  # the same for every model
    shape = (len(runs), alphas.size)
    data = {k: np.full(shape, np.nan) for k in ("a_max", "daf_u", "a_deck_max")}
    for m, (model, own) in enumerate(runs.items()):
        out = map_point(model, case, own, dt, free_time)
        where = np.searchsorted(alphas, own - 1e-12)
        for key in data:
            data[key][m, where] = out[key]
    units = {
        "a_max": ("m s-2", "maximum absolute filtered mid-span acceleration"),
        "daf_u": ("1", "dynamic amplification factor of mid-span displacement"),
        "a_deck_max": ("m s-2", "maximum absolute filtered acceleration on the deck"),
    }
    return Record(
        {k: _var(("model", "alpha"), v, *units[k]) for k, v in data.items()},
        {"model": (("model",), np.array(list(runs)), {"long_name": "load model"}),
         "alpha": (("alpha",), alphas, {"units": "1", "long_name": "speed parameter v/(f_b d)"})},
        {"Conventions": "CF-1.10", "source": f"trainbridge {__version__}",
         "kappa": case.train.kappa(case.bridge), "gamma": case.train.gamma(case.bridge),
         "kappa_set": "own" if kappa is None else kappa,
         "gamma_set": "own" if gamma is None else gamma,
         "critical_speed_m_s": case.speed},
    )  # fmt: skip


def damping_job(
    span: float,
    band: str,
    speeds_kmh: np.ndarray,
    vehicle_model: str = "c",
    train="etr500y",
) -> Record:
    """One bridge of the damping study: the model c and moving-load envelopes of `train`,
    the equivalent additional damping for acceleration and displacement, eq. (6.13)."""
    from trainbridge.catalogue import load_train
    from trainbridge.envelope import Deck, moving_sweep, newmark_sweep
    from trainbridge.io import _var
    from trainbridge.version import __version__

    bridge = family_bridge(span, band)
    train = load_train(train) if isinstance(train, str) else train
    dt = study_dt(bridge)
    deck = Deck.of(bridge)
    u_static = postprocess.static_deflection(deck.basis, train.axle_offsets, train.axle_loads,
                                             float(bridge.outputs[0]))  # fmt: skip
    vehicle = newmark_sweep(deck, train, speeds_kmh, vehicle_model, dt, threads=1)
    zeta0 = float(deck.basis.zeta[0])
    cache: dict[float, dict[str, np.ndarray]] = {}

    def moving(dz: float) -> dict[str, np.ndarray]:
        if dz not in cache:
            damped = Deck.of(bridge.with_damping_ratio(zeta0 + dz))
            cache[dz] = moving_sweep(damped, train, speeds_kmh, dt)
        return cache[dz]

    target_a = float(np.max(vehicle["a_max"]))
    target_u = float(np.max(vehicle["u_max"]))
    dz_a = equivalent_damping(lambda dz: float(np.max(moving(dz)["a_max"])), target_a, zeta0)
    dz_u = equivalent_damping(lambda dz: float(np.max(moving(dz)["u_max"])), target_u, zeta0)
    base = moving(0.0)
    matched = moving(dz_a) if math.isfinite(dz_a) else {"a_max": np.full(len(speeds_kmh), np.nan)}
    rows = {
        "a_max": np.stack([base["a_max"], vehicle["a_max"], matched["a_max"]]),
        "daf_u": np.stack([base["u_max"], vehicle["u_max"],
                           np.full(len(speeds_kmh), np.nan)]) / u_static,
    }  # fmt: skip
    cases = np.array(["moving", vehicle_model, "moving_with_delta_zeta_a"])
    scalars = {
        "delta_zeta_a": (dz_a, "1", "equivalent additional damping, peak acceleration"),
        "delta_zeta_u": (dz_u, "1", "equivalent additional damping, peak displacement"),
        "delta_zeta_en1991": (damping_rules.additional_damping(span), "1",
                              "additional damping of EN 1991-2 eq. (6.13)"),
        "zeta": (zeta0, "1", "damping ratio, EN 1991-2 Table 6.6"),
        "f_b": (bridge.f1, "Hz", "fundamental frequency n0"),
        "mass_per_length": (bridge.mass_per_length, "kg m-1", "mass per length"),
        "bending_stiffness": (bridge.bending_stiffness, "N m2", "bending stiffness"),
        "peak_a_vehicle": (target_a, "m s-2", f"envelope peak of a_max, model {vehicle_model}"),
        "peak_a_moving": (float(np.max(base["a_max"])), "m s-2",
                          "envelope peak of a_max, moving load"),
    }  # fmt: skip
    data = {k: _var((), v, u, ln) for k, (v, u, ln) in scalars.items()}
    data["a_max"] = _var(("case", "speed_kmh"), rows["a_max"], "m s-2",
                         "maximum absolute filtered mid-span acceleration")  # fmt: skip
    data["daf_u"] = _var(("case", "speed_kmh"), rows["daf_u"], "1",
                         "dynamic amplification factor of mid-span displacement")  # fmt: skip
    return Record(data, {
        "case": (("case",), cases, {"long_name": "load model (and damping)"}),
        "speed_kmh": (("speed_kmh",), np.asarray(speeds_kmh, float),
                      {"units": "km h-1", "long_name": "train speed"}),
    }, {"Conventions": "CF-1.10", "source": f"trainbridge {__version__}", "span_m": span,
        "band": band, "train": train.name, "dt": dt, "deck_type": DECK_TYPE})  # fmt: skip


def damping_speeds(span: float, band: str, train="etr500y", low: float = 140.0,
                   high: float = 420.0) -> np.ndarray:  # fmt: skip
    """Speeds (km/h) of the damping study: every 5 km/h from 140 to 420 km/h and every 1 km/h
    within +-5 % of f_n d / i (modes up to the cut-off, i = 1 .. 4), as in a check."""
    from trainbridge.catalogue import load_train
    from trainbridge.eurocode import bridge_resonance_speeds, speed_grid

    train = load_train(train) if isinstance(train, str) else train
    resonances = bridge_resonance_speeds(family_bridge(span, band), train.characteristic_length)
    return speed_grid(low, high, resonances, step=5.0, fine_step=1.0)


# --- aggregation (workflow: rules aggregate_map and aggregate_damping)


def aggregate_map(points: dict[tuple, str], moving: dict, kappa_own: float, gamma_own: float):
    """The map on (kappa, gamma) from the job files: points {(kappa|None, gamma|None): file},
    moving {gamma|None: file}. R_a, R_u (alpha = 1), R_a_peak, R_u_peak (each model's own
    peak over the alpha grid), a_max of moving, c and a (alpha = 1), and D_a = a_max(a) /
    a_max(c) - 1 (when is a 1-DOF vehicle enough). None stands for the train's own value."""
    import xarray as xr

    from trainbridge.io import open_result

    def value(x, own):
        return own if x is None else x

    kappas = sorted({value(k, kappa_own) for k, _ in points})
    gammas = sorted({value(g, gamma_own) for _, g in points})
    names = ("R_a", "R_u", "R_a_peak", "R_u_peak", "a_max_moving", "a_max_c", "a_max_a", "D_a",
             "alpha_peak_c", "alpha_peak_moving")  # fmt: skip
    out = {n: np.full((len(kappas), len(gammas)), np.nan) for n in names}
    ref = {}
    for g, path in moving.items():
        with open_result(path) as ds:
            ref[g] = ds.sel(model="moving").load()
    for (k, g), path in points.items():
        i, j = kappas.index(value(k, kappa_own)), gammas.index(value(g, gamma_own))
        with open_result(path) as ds:
            mv, c, a = ref[g], ds.sel(model="c"), ds.sel(model="a").sel(alpha=1.0)
            alphas = ds.alpha.values
            r_a = reductions(mv.a_max.values, c.a_max.values, alphas)
            r_u = reductions(mv.daf_u.values, c.daf_u.values, alphas)
            out["R_a"][i, j], out["R_a_peak"][i, j] = r_a
            out["R_u"][i, j], out["R_u_peak"][i, j] = r_u
            out["a_max_moving"][i, j] = float(mv.a_max.sel(alpha=1.0))
            out["a_max_c"][i, j] = float(c.a_max.sel(alpha=1.0))
            out["a_max_a"][i, j] = float(a.a_max)
            out["alpha_peak_c"][i, j] = float(alphas[int(np.argmax(c.a_max.values))])
            out["alpha_peak_moving"][i, j] = float(alphas[int(np.argmax(mv.a_max.values))])
    out["D_a"] = out["a_max_a"] / out["a_max_c"] - 1.0
    units = {
        "R_a": ("1", "reduction of a_max by interaction, 1 - c / moving, alpha = 1"),
        "R_u": ("1", "reduction of DAF_u by interaction, 1 - c / moving, alpha = 1"),
        "R_a_peak": ("1", "reduction of the peak a_max over alpha 0.95-1.10"),
        "R_u_peak": ("1", "reduction of the peak DAF_u over alpha 0.95-1.10"),
        "a_max_moving": ("m s-2", "a_max of the moving load, alpha = 1"),
        "a_max_c": ("m s-2", "a_max of vehicle model c, alpha = 1"),
        "a_max_a": ("m s-2", "a_max of vehicle model a, alpha = 1"),
        "D_a": ("1", "a_max(model a) / a_max(model c) - 1, alpha = 1"),
        "alpha_peak_c": ("1", "alpha of the peak a_max, model c"),
        "alpha_peak_moving": ("1", "alpha of the peak a_max, moving load"),
    }
    ds = xr.Dataset(
        {n: (("kappa", "gamma"), v, {"units": units[n][0], "long_name": units[n][1]})
         for n, v in out.items()},
        coords={"kappa": ("kappa", kappas, {"units": "1", "long_name": "frequency ratio f_vb/f_b"}),
                "gamma": ("gamma", gammas, {"units": "1", "long_name": "mass ratio M_v/M_b"})},
        attrs={"Conventions": "CF-1.10", "kappa_reference": kappa_own,
               "gamma_reference": gamma_own},
    )  # fmt: skip
    fit = fit_reduction(*np.meshgrid(kappas, gammas, indexing="ij"), out["R_a"])
    ds.attrs.update({f"fit_R_a_{k}": v for k, v in fit.items()})
    return ds


def aggregate_damping(files: Sequence[str]):
    """The damping study's table: one row per (span, band), Delta zeta_eq for acceleration
    and displacement next to eq. (6.13), all fractions."""
    import pandas as pd

    from trainbridge.io import open_result

    rows = []
    for path in files:
        with open_result(path) as ds:
            rows.append({"span_m": float(ds.attrs["span_m"]), "band": ds.attrs["band"],
                         **{k: float(ds[k]) for k in (
                             "f_b", "mass_per_length", "zeta", "delta_zeta_a", "delta_zeta_u",
                             "delta_zeta_en1991", "peak_a_vehicle", "peak_a_moving")}})  # fmt: skip
    df = pd.DataFrame(rows).sort_values(["band", "span_m"]).reset_index(drop=True)
    df["en1991_unconservative_a"] = df.delta_zeta_en1991 > df.delta_zeta_a
    return df


def damping_dataset(df):
    """The damping table as a Dataset on (band, span), CF units (fractions are '1')."""

    units = {"f_b": ("Hz", "fundamental frequency n0"),
             "mass_per_length": ("kg m-1", "mass per length, mass_rule"),
             "zeta": ("1", "damping ratio, EN 1991-2 Table 6.6"),
             "delta_zeta_a": ("1", "equivalent additional damping, peak acceleration"),
             "delta_zeta_u": ("1", "equivalent additional damping, peak displacement"),
             "delta_zeta_en1991": ("1", "additional damping of EN 1991-2 eq. (6.13)"),
             "peak_a_vehicle": ("m s-2", "envelope peak of a_max, vehicle model c"),
             "peak_a_moving": ("m s-2", "envelope peak of a_max, moving load")}  # fmt: skip
    ds = df.drop(columns=["en1991_unconservative_a"]).set_index(["band", "span_m"]).to_xarray()
    ds = ds.rename({"span_m": "span"})
    for name, (unit, long_name) in units.items():
        ds[name].attrs = {"units": unit, "long_name": long_name}
    ds["span"].attrs = {"units": "m", "long_name": "span L"}
    ds["band"].attrs = {"long_name": "EN 1991-2 Figure 6.10 frequency band"}
    ds.attrs = {"Conventions": "CF-1.10", "deck_type": DECK_TYPE,
                "mass_rule": f"m = {MASS_BASE:g} + {MASS_SLOPE:g} L kg/m"}  # fmt: skip
    return ds
