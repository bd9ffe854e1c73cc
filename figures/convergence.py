"""The convergence study: the time-step error of μeff, Rs and the energy ledger against dt
(experiments/convergence.toml, figures/time_step.py) -> figures/out/convergence.png."""
import numpy as np

import style
import time_step
from style import plt


def main():
    study = time_step.study()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10.0, 4.2))
    colours = style.ordered_colours(4)
    cases = sorted({(c.mu, c.rotations) for c in study}, key=lambda k: (k[0], not k[1]))
    colour = {case: colours[i] for i, case in enumerate(cases)}
    markers = {"μeff (pressing contacts)": "o", "sliding ratio Rs": "D", "net friction |ΣT|/ΣN": "^"}
    for c in study:
        x = c.dt_fractions
        if c.statistic in markers:
            if c.limit == 0.0:  # (no relative error of a statistic whose limit is 0)
                continue
            rel = np.abs(c.errors) / abs(c.limit)
            noise = 2 * c.noise / abs(c.limit)
            shown = rel > 0  # (a log scale: an error of exactly 0 is left out)
            filled = c.resolved & shown
            empty = ~c.resolved & shown
            col = colour[(c.mu, c.rotations)]
            order = f", order {c.order:.1f}" if np.isfinite(c.order) else ""
            ax.plot(x[:-2][shown[:-2]], rel[:-2][shown[:-2]], color=col, linewidth=0.8,
                    linestyle="-" if c.rotations else "--")
            ax.scatter(x[:-2][filled[:-2]], rel[:-2][filled[:-2]], color=col,
                       marker=markers[c.statistic], zorder=3,
                       label=f"{c.statistic}, {c.case}{order}")
            ax.scatter(x[:-2][empty[:-2]], rel[:-2][empty[:-2]], facecolors="none",
                       edgecolors=col, marker=markers[c.statistic], zorder=3)
            ax.plot(x[:-2][noise[:-2] > 0], noise[:-2][noise[:-2] > 0], color=col, linewidth=0.5,
                    linestyle=":")
        else:
            col = colour[(c.mu, c.rotations)]
            order = f", order {c.order:.2f}" if np.isfinite(c.order) else ""
            bx.plot(x, c.errors, color=col, marker="s" if not c.rotations else "o",
                    linestyle="-" if c.rotations else "--", label=f"{c.case}{order}")
    default = time_step.DEFAULT_DT_FRACTION
    for a in (ax, bx):
        a.set_xscale("log")
        a.set_yscale("log")
        a.axvline(default, color="0.6", linewidth=0.8)
        a.set_xlabel(r"time step $dt / t_c$")
    ref = np.array([0.08, 0.005])
    ax.plot(ref, 0.02 * (ref / 0.08) ** 2, color="0.4", linewidth=0.8, linestyle="-.",
            label=r"$\propto dt^2$")
    ax.axhline(0.01, color="0.3", linewidth=0.8, linestyle=":")
    ax.text(0.08, 0.0105, "1 %", fontsize=7, color="0.3", ha="right", va="bottom")
    ax.set_ylabel("|error| / dt → 0 limit (mean of the packings)")
    ax.set_title("(a) probe statistics; filled: the error exceeds twice its standard error\n"
                 "over the packings (dotted: that level)")
    ax.legend(loc="upper center", fontsize=6, bbox_to_anchor=(0.5, -0.16), ncol=2)
    bx.axhline(1e-4, color="0.3", linewidth=0.8, linestyle=":")
    bx.text(0.08, 1.1e-4, "SPEC §4: 1e-4", fontsize=7, color="0.3", ha="right", va="bottom")
    bx.plot(ref, 3e-4 * (ref / 0.08) ** 2, color="0.4", linewidth=0.8, linestyle="-.",
            label=r"$\propto dt^2$")
    bx.set_ylabel("largest ledger residual / W_vane")
    bx.set_title("(b) the energy ledger, mean of the packings")
    bx.legend(loc="upper center", fontsize=6, bbox_to_anchor=(0.5, -0.16), ncol=1)
    for a in (ax, bx):
        a.text(default, a.get_ylim()[0], " default tc/50", rotation=90, fontsize=7, color="0.4",
               va="bottom", ha="right")
    fig.suptitle("Time-step error of the runs of fig. 8 (μ' = 0.2, 500 rpm), "
                 f"{study[0].values.shape[1]} packings per point", fontsize=9, y=1.04)
    fig.subplots_adjust(wspace=0.3)
    style.save(fig, "convergence")


if __name__ == "__main__":
    main()
