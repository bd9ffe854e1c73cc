"""The convergence study: the time-step error of μeff, the net friction, Rs and the energy ledger
against dt (experiments/convergence.toml, figures/time_step.py) -> figures/out/convergence.png."""
import numpy as np

import style
import time_step
import vanedem_data as vd
from style import plt


def draw_errors(ax, study, statistics, title):
    """The mean relative error over the packings at each step, ± twice its standard error, and
    the fitted C h^2 (lines), for the statistics named, every case."""
    cases = sorted({(c.mu, c.rotations) for c in study}, key=lambda k: (k[0], not k[1]))
    colours = dict(zip(cases, style.ordered_colours(len(cases))))
    markers = dict(zip(statistics, ["o", "D", "^"]))
    fine = np.geomspace(study[0].dt_fractions[-1], study[0].dt_fractions[0], 50)
    shift = 1.0
    for c in study:
        if c.statistic not in statistics or c.limit == 0.0:
            continue
        colour = colours[(c.mu, c.rotations)]
        x = c.dt_fractions * shift  # (side by side: the points of one step apart)
        shift *= 1.04
        ax.errorbar(x, 100 * c.errors / abs(c.limit), yerr=200 * c.noise / abs(c.limit),
                    color=colour, marker=markers[c.statistic], linestyle="none", capsize=2,
                    markerfacecolor=colour if c.rotations else "none",
                    label=f"{c.statistic}, {c.case}")
        ax.plot(fine, 100 * c.second_order[0] * fine ** 2 / abs(c.limit), color=colour,
                linewidth=0.8, linestyle="-" if c.rotations else "--")
    ax.axhline(0, color="0.5", linewidth=0.6)
    for level in (-1, 1):
        ax.axhline(level, color="0.3", linewidth=0.8, linestyle=":")
    ax.set_xscale("log")
    ax.set_ylabel("error / dt → 0 limit (%)")
    ax.set_title(title)
    ax.legend(loc="upper center", fontsize=6, bbox_to_anchor=(0.5, -0.16), ncol=1)


def main():
    runs = vd.figure_runs(time_step.EXPERIMENT)
    study = time_step.study(runs)
    engine = runs[0][1].engine
    fig, (ax, bx, cx) = plt.subplots(1, 3, figsize=(12.5, 4.2))
    draw_errors(ax, study, ["μeff (pressing contacts)"], "(a) μeff, mean of the packings ± 2 s.e.;\n"
                "lines: the fitted C dt², dotted: ±1 %")
    draw_errors(bx, study, ["net friction |ΣT|/ΣN", "sliding ratio Rs"],
                "(b) net friction and sliding ratio (rotations free)")
    cases = sorted({(c.mu, c.rotations) for c in study}, key=lambda k: (k[0], not k[1]))
    colours = dict(zip(cases, style.ordered_colours(len(cases))))
    for c in study:
        if c.limit != 0.0:
            continue
        cx.plot(c.dt_fractions, c.errors, color=colours[(c.mu, c.rotations)],
                marker="o" if c.rotations else "s", linestyle="-" if c.rotations else "--",
                label=f"{c.case}, order {c.order:.2f}")
    if any(c.limit == 0.0 for c in study):
        ref = np.array([study[0].dt_fractions[0], study[0].dt_fractions[-1]])
        cx.plot(ref, 3e-4 * (ref / ref[0]) ** 2, color="0.4", linewidth=0.8, linestyle="-.",
                label=r"$\propto dt^2$")
        cx.axhline(1e-4, color="0.3", linewidth=0.8, linestyle=":")
        cx.text(ref[0], 1.1e-4, "SPEC §4: 1e-4", fontsize=7, color="0.3", ha="right", va="bottom")
        cx.set_yscale("log")
        cx.legend(loc="upper center", fontsize=6, bbox_to_anchor=(0.5, -0.16), ncol=1)
    else:   # runs of a code that gives no energy ledger
        cx.text(0.5, 0.5, f"no energy ledger in {engine}'s runs:\nno elastic energy, friction or\n"
                "damping dissipation (docs/lammps.md)", transform=cx.transAxes, ha="center",
                va="center", fontsize=8, color="0.3")
    cx.set_xscale("log")
    cx.set_ylabel("largest ledger residual / W_vane")
    cx.set_title("(c) the energy ledger, mean of the packings")
    default = time_step.DEFAULT_DT_FRACTION
    for a in (ax, bx, cx):
        a.set_xlabel(r"time step $dt / t_c$")
        a.axvline(default, color="0.6", linewidth=0.8)
        a.annotate(" default tc/50", (default, 0.02), xycoords=("data", "axes fraction"),
                   rotation=90, fontsize=7, color="0.4", va="bottom", ha="right")
    whose = "" if engine == "vanedem" else f" made by {engine}"
    fig.suptitle(f"Time-step error of the runs of fig. 8 (μ' = 0.2, 500 rpm){whose}, "
                 f"{study[0].values.shape[1]} packings per point", fontsize=9, y=1.04)
    fig.subplots_adjust(wspace=0.3)
    style.save(fig, "convergence")


if __name__ == "__main__":
    main()
