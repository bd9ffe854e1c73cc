"""The one matplotlib style of the figures (Agg backend, no display needed)."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import vanedem_data  # noqa: E402

plt.rcParams.update({
    "figure.figsize": (5.0, 3.6),
    "figure.dpi": 150,
    "savefig.dpi": 150,
    "savefig.bbox": "tight",
    "font.size": 9,
    "axes.titlesize": 9,
    "axes.labelsize": 9,
    "legend.fontsize": 7.5,
    "legend.frameon": False,
    "lines.linewidth": 1.2,
    "lines.markersize": 4,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
})

# Colours for ordered parameter values (μ, Ω, layers): a perceptually ordered map.
def ordered_colours(n: int):
    cmap = plt.get_cmap("viridis")
    return [cmap(0.9 * i / max(n - 1, 1)) for i in range(n)]


FREE_STYLE = {"marker": "o", "linestyle": "-"}
BLOCKED_STYLE = {"marker": "s", "linestyle": "--", "markerfacecolor": "none"}
NET_STYLE = {"marker": "^", "linestyle": "-."}   # the net friction |ΣT|/ΣN (figs 8, 9)


def save(fig, name: str) -> None:
    """Write figures/out/<name>.png and .pdf."""
    out = vanedem_data.out_dir()
    fig.savefig(out / f"{name}.png")
    fig.savefig(out / f"{name}.pdf")
    plt.close(fig)
    print(f"wrote {out / name}.png and .pdf")
