"""The figures' common style: the paper's line conventions, axis labels with units, one
figure layout with the caption underneath, written atomically."""

import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from trainbridge.io import atomic_write

__all__ = ["EI_STYLE", "LABELS", "STYLE", "decorate", "finish", "new_figure", "plt"]


# the paper's line conventions, distinguishable in print
STYLE = {
    "moving": dict(color="black", linestyle="-", label="moving load"),
    "a": dict(color="0.55", linestyle="-", label="vehicle model a"),
    "b": dict(color="black", linestyle="--", label="vehicle model b"),
    "c": dict(color="0.55", linestyle="--", label="vehicle model c"),
}
LABELS = {
    "daf_u": r"DAF$_u$ [-]",
    "a_max": r"max. acceleration at mid-span [m/s$^2$]",
    "alpha": r"speed parameter $\alpha$ [-]",
    "kappa": r"frequency parameter $\kappa$ [-]",
    "gamma": r"mass parameter $\gamma$ [-]",
    "zeta": r"damping ratio $\zeta$ [%]",
}
EI_STYLE = {0.5: dict(color="0.6", linewidth=0.9), 1.0: dict(color="black", linewidth=1.4),
            2.0: dict(color="0.6", linewidth=2.6)}  # fmt: skip


def new_figure(n_axes: int = 1, width: float = 6.0, height: float = 4.2):
    fig, axes = plt.subplots(1, n_axes, figsize=(width * n_axes**0.8, height), squeeze=False)
    return fig, list(axes[0])


def finish(fig, out: dict[str, str], caption: str) -> None:
    width = int(fig.get_figwidth() * 17)
    wrapped = textwrap.wrap(caption, width)
    fig.text(0.01, 0.005, "\n".join(wrapped), fontsize=6.5, va="bottom",
             ha="left", color="0.25")  # fmt: skip
    # room for the caption: 9 % of the height, more where its lines need it (6.5 pt text)
    room = (len(wrapped) * 6.5 * 1.25 + 12.0) / (fig.get_figheight() * 72.0)
    fig.tight_layout(rect=(0, max(0.09, room), 1, 1))
    for path in out.values():  # each file complete or absent (a temporary name, renamed)
        fmt = Path(path).suffix.lstrip(".")
        atomic_write(path, lambda tmp, fmt=fmt: fig.savefig(tmp, dpi=150, format=fmt))
    plt.close(fig)


def decorate(ax, xlabel: str, ylabel: str, legend_size: float = 8, opaque: bool = False,
             outside: bool = False) -> None:  # fmt: skip
    """Axis labels (with units), a light grid and a frameless legend: every panel alike.
    opaque: the legend on a white ground, for panels whose lines (a limit) would run
    through its text; outside: the legend right of the axes, for panels with many curves."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, color="0.9", linewidth=0.6)
    if outside:
        ax.legend(frameon=False, fontsize=legend_size, loc="upper left",
                  bbox_to_anchor=(1.01, 1.0))  # fmt: skip
    elif opaque:
        legend = ax.legend(frameon=True, fontsize=legend_size, framealpha=1.0, edgecolor="none")
        legend.set_zorder(10)
    else:
        ax.legend(frameon=False, fontsize=legend_size)
