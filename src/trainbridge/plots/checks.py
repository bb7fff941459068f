"""The figures of a Eurocode check: one drawing function per figure kind, in DRAW.

Called by the workflow's rule check_figure (workflow/scripts/check_figures.py) and by
`trainbridge check`. Inputs: the check's envelope files
(results/checks/<name>/envelopes/<variant>/<train>.nc), its summary.csv and the
governing passage (governing.nc). Every curve is read from those files.
"""

from collections.abc import Callable

import numpy as np

import trainbridge.eurocode as checks
from trainbridge.eurocode.checkfile import Check
from trainbridge.io import open_result
from trainbridge.plots.style import decorate, finish, new_figure, plt

VARIANT_STYLE = {"lower": "-", "nominal": "-", "upper": ":"}


#: the real trains' colours, apart from the HSLM-A trains' viridis scale
REAL_COLORS = ("crimson", "darkorange", "saddlebrown", "magenta", "darkviolet", "slategray",
               "olive", "deepskyblue")  # fmt: skip


def _colors(labels):
    cmap = plt.get_cmap("viridis")
    hslm = [t for t in labels if t.startswith("hslm")]
    colors = {t: cmap(i / max(1, len(hslm) - 1) * 0.9) for i, t in enumerate(hslm)}
    real = [t for t in dict.fromkeys(labels) if t not in colors]
    colors.update({t: REAL_COLORS[i % len(REAL_COLORS)] for i, t in enumerate(real)})
    return colors


def _curves(ax, envelopes, var, model, scale=1.0, max_speed=np.inf):
    labels = sorted({t for _, t in envelopes}, key=lambda t: (not t.startswith("hslm"),
                                                              len(t), t))  # fmt: skip
    colors = _colors(labels)
    for (variant, train), ds in sorted(envelopes.items(), key=lambda kv: labels.index(kv[0][1])):
        if model not in ds.model.values:
            continue
        y = ds[var].sel(model=model, train=train)
        keep = np.isfinite(y.values) & (ds.speed_kmh.values <= max_speed + 1e-9)
        if not keep.any():
            continue
        ax.plot(ds.speed_kmh.values[keep], scale * y.values[keep], VARIANT_STYLE[variant],
                color=colors[train], linewidth=1.0,
                label=f"{train}" if variant != "upper" else None)  # fmt: skip


def draw_acceleration(check, envelopes, summary, governing, out):
    """Peak deck acceleration against speed, every train, with the EN 1990 limit."""
    models = ["moving"] + ([check.vehicle_model] if check.runs_vehicles else [])
    fig, axes = new_figure(len(models), width=8.0)  # the legend right of the axes
    limit = check.national_annex.deck_acceleration_limit[check.track]
    deck = checks.deck_row(summary)
    for ax, model in zip(axes, models, strict=True):
        if model != "moving":  # the same trains as moving loads, for comparison
            for (variant, train), ds in envelopes.items():
                if model in ds.model.values:
                    y = ds.a_deck_max.sel(model="moving", train=train).values
                    ax.plot(ds.speed_kmh.values, y, VARIANT_STYLE[variant], color="0.6",
                            linewidth=0.8, label=f"{train}, moving load"
                            if variant != "upper" else None)  # fmt: skip
        _curves(ax, envelopes, "a_deck_max", model)
        ax.axhline(limit, color="black", linestyle="--", linewidth=1.0,
                   label=f"limit {limit:g} m/s² ({check.track.replace('_', ' ')})")  # fmt: skip
        if model == "moving":
            _speed_lines(ax, check, summary)
        ax.set_title("moving loads" if model == "moving" else f"vehicle model {model}",
                     fontsize=9)  # fmt: skip
        decorate(ax, "train speed [km/h]", r"peak deck acceleration [m/s$^2$]", legend_size=6,
                 outside=True)  # fmt: skip
    loaded = (" On a deck with torsion: the largest over its output lines, each track loaded "
              "in turn (summary.md names the track and the line)."
              if check.base_bridge().has_torsion else "")  # fmt: skip
    finish(fig, out, f"Check {check.name}: peak filtered deck acceleration (EN 1990 "
            "A2.4.4.2.1) against speed; solid the lower mass estimate, dotted the upper. "
            f"The deck acceleration criterion: {deck['verdict']}, {deck['value']:.2f} m/s² for "
            f"{deck['train']} at {deck['speed_kmh']:g} km/h (up to 1.2 x the line speed; the "
            "check's verdict over every criterion: summary.md). Vertical lines: the design "
            "speed 1.2 x line speed" + (", and 1.2 x the maximum permissible line speed by the "
            "deck acceleration" if _permissible_deck(summary) else " (the deck acceleration "
            "sets no permissible speed below the scan's top, or none)") + "." + loaded)  # fmt: skip


def _permissible_deck(summary) -> float | None:
    """The deck acceleration's permissible line speed where it is a value (km/h), else
    None (a lower bound, or none)."""
    row = next((r for r in summary if r["criterion"].startswith(
        f"{checks.PERMISSIBLE} by the peak deck acceleration")), None)  # fmt: skip
    if row is not None and np.isfinite(row["value"]) and ">=" not in row["criterion"]:
        return float(row["value"])
    return None


def _speed_lines(ax, check, summary):
    """1.2 x the line speed and 1.2 x the permissible line speed (deck acceleration)."""
    factor = check.national_annex.speed_factor
    ax.axvline(check.design_speed_kmh, color="0.35", linestyle=":", linewidth=1.0,
               label=f"{factor:g} × line speed {check.line_speed_kmh:g} km/h")  # fmt: skip
    v = _permissible_deck(summary)
    if v is not None:
        ax.axvline(factor * v, color="tab:green", linestyle="-.", linewidth=1.0,
                   label=f"{factor:g} × permissible line speed {v:g} km/h (deck "
                         "acceleration)")  # fmt: skip


def draw_phi_dyn(check, envelopes, summary, governing, out):
    """phi'_dyn = max y_dyn / y_stat - 1 against speed (moving loads)."""
    fig, (ax,) = new_figure(width=6.2)
    _curves(ax, envelopes, "phi_dyn", "moving")
    decorate(ax, "train speed [km/h]", r"dynamic increment $\varphi'_{dyn}$ [-]",
              legend_size=6)  # fmt: skip
    row = next(r for r in summary if r["clause"].startswith("EN 1991-2 6.4.6.5(3)"))
    finish(fig, out, f"Check {check.name}: phi'_dyn of the mid-span displacement of span 1 "
            "(EN 1991-2 6.4.6.5(3)) under moving loads; solid lower mass, dotted upper. The "
            f"dynamic design value is {1e3 * row['value']:.2f} mm against Phi x alpha x LM71 = "
            f"{1e3 * row['limit']:.2f} mm (section forces: the figure 'sections').")  # fmt: skip


def draw_sections(check, envelopes, summary, governing, out):
    """Bending moments and shear forces along the deck: Phi x alpha x LM71 (lines, from the
    static influence lines) and the dynamic design values (1 + phi'_dyn + phi''/2) x train
    (markers) at the check's sections, EN 1991-2 6.4.6.5(3)."""
    from trainbridge.eurocode.verdicts import at_design_speeds, section_rows

    ds = next(iter(envelopes.values()))
    phi = ds.attrs["dynamic_factor"]
    rows = section_rows(check, at_design_speeds(check, envelopes))
    x, sx = ds.x_profile.values, ds.section_x.values
    fig, axes = new_figure(2, width=4.6)
    panels = ((axes[0], ("bending_moment_max", "bending_moment_min"), "bending moment [kN m]"),
              (axes[1], ("shear_force_max", "shear_force_min"), "shear force [kN]"))  # fmt: skip
    loads = [(p, m) for m, p in (("LM71", "lm71"), ("SW/0", "sw0"))
             if f"{p}_bending_moment_max_profile" in ds]  # fmt: skip
    for ax, names, ylabel in panels:
        for k, name in enumerate(names):
            for prefix, load in loads:
                ax.plot(x, phi * ds[f"{prefix}_{name}_profile"].values / 1e3,
                        color="black" if prefix == "lm71" else "tab:blue", linewidth=1.0,
                        linestyle="-" if prefix == "lm71" else "--",
                        label=f"Φ × α × {load}, Φ = {phi:.3f}" if k == 0 else None)  # fmt: skip
            mine = [r for r in rows if r["effect"] == name]
            sign = -1.0 if name.endswith("_min") else 1.0
            reversed_ = [r for r in mine if r["criterion"].startswith("reversed effect")]
            design = [r for r in mine if r not in reversed_]
            ax.plot(
                [sx[r["section"]] for r in design],
                [sign * r["value"] / 1e3 for r in design],
                "o",
                color="crimson",
                markersize=4,
                label="dynamic design value" if k == 0 else None,
            )
            if reversed_:
                ax.plot([sx[r["section"]] for r in reversed_],
                        [sign * r["value"] / 1e3 for r in reversed_], "x", color="darkorange",
                        markersize=6, markeredgewidth=1.5,
                        label="reversed effect (dynamic only)")  # fmt: skip
        ax.axhline(0.0, color="0.5", linewidth=0.6)
        for xs in check.base_bridge().supports_x:
            ax.axvline(xs, color="0.85", linewidth=0.6)
        decorate(ax, "position along the deck x [m]", ylabel, legend_size=6, opaque=True)
    design = [r for r in rows if not r["criterion"].startswith("reversed effect")]
    governed = sum(r["value"] > r["limit"] for r in design)
    reference = " and SW/0 (dashed)" if len(loads) > 1 else ""
    finish(fig, out, f"Check {check.name}: bending moments (sagging positive) and shear "
            f"forces, EN 1991-2 6.4.6.5(3): lines Phi x alpha x LM71{reference} (static), "
            "dots the largest (1 + phi'_dyn + phi''/2) x train of each sign over trains, "
            "mass variants and speeds (moving loads, with the static correction), crosses "
            "the effects only the dynamic response makes. The dynamic analysis governs "
            f"{governed} of {len(design)} section effects; {len(rows) - len(design)} "
            "reversed (summary.md).")  # fmt: skip


def draw_governing(check, envelopes, summary, governing, out):
    """The governing passage: filtered acceleration at the first output point."""
    row = checks.deck_row(summary)
    with open_result(governing) as ds:
        fig, (ax,) = new_figure(width=7.0, height=3.8)
        ax.plot(ds.time, ds.a_mid, color="0.75", linewidth=0.5, label="unfiltered")
        ax.plot(ds.time, ds.a_mid_filtered, color="black", linewidth=0.8, label="filtered")
        limit = check.national_annex.deck_acceleration_limit[check.track]
        for sign in (1, -1):
            ax.axhline(sign * limit, color="black", linestyle="--", linewidth=0.9,
                       label="limit" if sign > 0 else None)  # fmt: skip
        decorate(ax, "time [s]", r"acceleration at the first output point [m/s$^2$]",
                 opaque=True)  # fmt: skip
    where = ("mid-span of span 1, on the deck axis; the deck maximum, "
             f"{row['value']:.2f} m/s², is on the line the summary names: figure 'lines'"
             if check.base_bridge().has_torsion else
             f"mid-span of span 1; the deck maximum is {row['value']:.2f} m/s²")  # fmt: skip
    finish(fig, out, f"Check {check.name}: the passage that governs the deck acceleration, "
            f"{row['train']} ({row['model']}) at {row['speed_kmh']:g} km/h, mass "
            f"{row['variant']}: vertical acceleration at the first output point "
            f"({where}).")  # fmt: skip


def draw_car_body(check, envelopes, summary, governing, out):
    """Car-body vertical acceleration against speed with the EN 1990 comfort levels."""
    fig, (ax,) = new_figure(width=6.2)
    _curves(ax, envelopes, "car_body_acc_max", check.vehicle_model,
            max_speed=check.line_speed_kmh)  # fmt: skip
    for name, level in check.national_annex.comfort_levels.items():
        ax.axhline(level, color="0.3", linestyle="--", linewidth=0.8)
        ax.text(ax.get_xlim()[0], level, f" {name.replace('_', ' ')} ({level:g})", fontsize=6,
                va="bottom")  # fmt: skip
    decorate(ax, "train speed [km/h]", r"car-body vertical acceleration [m/s$^2$]",
              legend_size=6)  # fmt: skip
    finish(fig, out, f"Check {check.name}: maximum car-body vertical acceleration of any car "
            f"(vehicle model {check.vehicle_model}, low-pass 20 Hz) up to the line speed, "
            "against the comfort levels of EN 1990 A2.4.4.3 (Table A2.9).")  # fmt: skip


def draw_lines(check, envelopes, summary, governing, out):
    """A 3-D deck: the largest filtered acceleration along each line across the deck (the
    tracks, the edges) during the governing passage, with the limit."""
    row = checks.deck_row(summary)
    limit = check.national_annex.deck_acceleration_limit[check.track]
    fig, (ax,) = new_figure(width=6.2)
    with open_result(governing) as ds:
        x = ds.deck_x.values
        for k, name in enumerate(ds.line.values):
            ax.plot(x, ds.a_deck_line.values[k], linewidth=1.2,
                    label=f"{name} (y = {float(ds.line_y.values[k]):+g} m)")  # fmt: skip
        track = ds.attrs.get("loaded_track", "")
    ax.axhline(limit, color="black", linestyle="--", linewidth=1.0, label=f"limit {limit:g} m/s²")
    for xs in check.base_bridge().supports_x:
        ax.axvline(xs, color="0.85", linewidth=0.6)
    decorate(ax, "position along the deck x [m]", r"largest filtered acceleration [m/s$^2$]",
             legend_size=6, opaque=True)  # fmt: skip
    finish(fig, out, f"Check {check.name}: the largest filtered deck acceleration along each "
            f"line across the deck during the governing passage ({row['train']}, "
            f"{row['speed_kmh']:g} km/h, mass {row['variant']}, track {track} loaded), "
            "w + y theta (EN 1990 A2.4.4.2.1(4)P).")  # fmt: skip


def twist_curves(check, envelopes) -> tuple[np.ndarray, np.ndarray, np.ndarray, str]:
    """The twist figure's curves along the twist points x (m): Phi x the larger static
    reference, the trains' largest dynamic twist x (1 + phi''/2) (m), and the static loads'
    names; the twist rows' values are their maxima."""
    from trainbridge.eurocode import verdicts

    ds0 = next(iter(envelopes.values()))
    references = verdicts.reference_twists(ds0)
    static = ds0.attrs["dynamic_factor"] * np.max([v for _, v in references], axis=0)
    loads = " / ".join(dict.fromkeys(load for load, _ in references))
    dynamic = np.zeros(ds0.twist_point.size)
    for *_, values, on_dynamic in verdicts.dynamic_twists(check, envelopes):
        dynamic = np.fmax(dynamic, on_dynamic * np.nanmax(values, axis=0))
    return ds0.twist_point.values, static, dynamic, loads


def draw_twist(check, envelopes, summary, governing, out):
    """A deck with torsion: the deck twist over 3 m along the deck, Phi x alpha x LM71 (SW/0
    on a continuous deck where larger; each track in turn) and the trains' dynamic response
    x (1 + phi''/2) (the largest over trains, variants and design speeds): what the twist
    rows judge (verdicts.reference_twists, dynamic_twists), against Table A2.7's limit."""
    from trainbridge.eurocode import rules

    x, static, dynamic, loads = twist_curves(check, envelopes)
    phi = next(iter(envelopes.values())).attrs["dynamic_factor"]
    limit, band = rules.twist_limit(check.line_speed_kmh, check.national_annex.twist_limits)
    fig, (ax,) = new_figure(width=6.2)
    ax.plot(x, 1e3 * static, color="black", linewidth=1.2,
            label=f"Φ × α × {loads}, Φ = {phi:.3f}")  # fmt: skip
    careful = check.track_maintenance == "careful"
    ax.plot(x, 1e3 * dynamic, color="crimson", linewidth=1.2,
            label=f"trains, dynamic × (1 + {'φ″/2' if careful else 'φ″'}) (moving loads, "
                  "design speeds)")  # fmt: skip
    pp = "phi''/2" if careful else "phi''"
    ax.axhline(1e3 * limit, color="black", linestyle="--", linewidth=1.0,
               label=f"{band} = {1e3 * limit:g} mm (EN 1990 Table A2.7)")  # fmt: skip
    decorate(ax, "start of the 3 m, x [m]", "deck twist over 3 m at the gauge [mm]",
             legend_size=6, opaque=True)  # fmt: skip
    finish(fig, out, f"Check {check.name}: the deck twist t = s (theta(x) - theta(x + 3 m)) at "
            "the track gauge along the deck, each track loaded in turn (EN 1990 A2.4.4.2.2): "
            f"Phi x alpha x {loads} and the trains' dynamic response x (1 + {pp}), as the "
            "twist rows judge them, against Table A2.7.")  # fmt: skip


DRAW: dict[str, Callable] = {
    "acceleration": draw_acceleration,
    "phi_dyn": draw_phi_dyn,
    "governing": draw_governing,
    "lines": draw_lines,
    "twist": draw_twist,
    "car_body": draw_car_body,
    "sections": draw_sections,
}


def draw(kind, check_file, envelope_files, summary_file, governing, out) -> None:
    """Figure `kind` of a check (a Check, or its file) from its files, into out (pdf, png)."""
    check = check_file if isinstance(check_file, Check) else checks.load_check(check_file)
    DRAW[kind](check, checks.read_envelopes(envelope_files), checks.read_summary(summary_file),
               governing, out)  # fmt: skip
