"""Fig. 9: mean effective friction vs mean sliding ratio Rs (free-rotation runs of fig. 8):
SPEC's μeff = Σ|T|/ΣN (Eq. 7), and the net friction |ΣT⃗|/ΣN when the run files hold the
vector sum of the tangential forces."""
import sys

import numpy as np

import stats
import style
import vanedem_data as vd
from matplotlib.lines import Line2D
from style import plt


def main():
    runs = vd.figure_runs("fig09")
    mu_groups = vd.ensemble(runs, ["contact.mu_wall"], vd.run_mu_eff)
    rs_groups = vd.ensemble(runs, ["contact.mu_wall"], vd.run_sliding_ratio)
    lacking = [str(d.path) for _, d in runs if not vd.has_net_friction(d)]
    if lacking:
        print(f"fig09: no net-friction points, {len(lacking)} run files lack probe_sum_Tx/Tz "
              f"(made by an older engine; `make fig09` remakes them), e.g. {lacking[0]}",
              file=sys.stderr)
        net_groups = {}
    else:
        net_groups = vd.ensemble(runs, ["contact.mu_wall"], vd.run_net_friction)
    fig, ax = plt.subplots(figsize=(5.4, 3.9))
    colours = style.ordered_colours(len(mu_groups))
    for (key, mu_values), colour in zip(mu_groups.items(), colours):
        m, dm, n = stats.mean_ci(mu_values)
        r, dr, _ = stats.mean_ci(rs_groups[key])
        ax.errorbar(r, m, xerr=dr, yerr=dm, color=colour, marker="o", capsize=2,
                    label=f"μ = {key[0]:g}")
        if key in net_groups:
            g, dg, _ = stats.mean_ci(net_groups[key])
            ax.errorbar(r, g, xerr=dr, yerr=dg, color=colour, marker="^", capsize=2,
                        markerfacecolor="none")
    single = 1 / (7 * np.sqrt(5 / 7))
    ax.plot([0], [single], marker="*", markersize=9, color="C3", linestyle="none",
            label=f"one bead rolling: 1/(7√(5/7)) = {single:.3f}")
    ax.axhline(0.33, color="0.5", linestyle=":", linewidth=0.8, label="paper's saturation 0.33")
    handles, labels = ax.get_legend_handles_labels()
    if net_groups:
        handles += [Line2D([], [], color="0.3", marker="o", linestyle="none"),
                    Line2D([], [], color="0.3", marker="^", markerfacecolor="none",
                           linestyle="none")]
        labels += ["Σ|T|/ΣN (SPEC Eq. 7)", "|ΣT|/ΣN (net)"]
    p = runs[0][1]
    ax.set_xlabel(r"mean sliding ratio $R_s = \langle|\dot x - R\dot\theta| / |\dot x|\rangle$")
    ax.set_ylabel(r"mean friction at the vane, $\Sigma|T|/\Sigma N$ or $|\Sigma\vec T|/\Sigma N$")
    ax.set_title(f"rotations free, μ' = {p['contact.mu_bead']:g}, Ω = {p['vane.rpm']:g} rpm; "
                 f"mean of {n} packings, 95 % CI")
    ax.set_xlim(0, None)
    ax.set_ylim(0, 1.55 * ax.get_ylim()[1])   # room for the legend above the points
    ax.legend(handles, labels, loc="upper right", ncol=3, fontsize=6.5)
    style.save(fig, "fig09")


if __name__ == "__main__":
    main()
