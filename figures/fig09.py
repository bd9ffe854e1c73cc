"""Fig. 9: mean effective friction vs mean sliding ratio Rs (free-rotation runs of fig. 8)."""
import numpy as np

import stats
import style
import vanedem_data as vd
from style import plt


def main():
    runs = vd.figure_runs("fig09")
    mu_groups = vd.ensemble(runs, ["contact.mu_wall"], vd.run_mu_eff)
    rs_groups = vd.ensemble(runs, ["contact.mu_wall"], vd.run_sliding_ratio)
    fig, ax = plt.subplots()
    colours = style.ordered_colours(len(mu_groups))
    for (key, mu_values), colour in zip(mu_groups.items(), colours):
        m, dm, n = stats.mean_ci(mu_values)
        r, dr, _ = stats.mean_ci(rs_groups[key])
        ax.errorbar(r, m, xerr=dr, yerr=dm, color=colour, marker="o", capsize=2,
                    label=f"μ = {key[0]:g}")
    single = 1 / (7 * np.sqrt(5 / 7))
    ax.plot([0], [single], marker="*", markersize=9, color="C3", linestyle="none",
            label=f"one bead rolling: T/N = 1/(7√(5/7)) = {single:.3f}")
    ax.axhline(0.33, color="0.5", linestyle=":", linewidth=0.8, label="paper's saturation 0.33")
    p = runs[0][1]
    ax.set_xlabel(r"mean sliding ratio $R_s = \langle|\dot x - R\dot\theta| / |\dot x|\rangle$")
    ax.set_ylabel(r"mean effective friction $\mu_\mathrm{eff}$")
    ax.set_title(f"rotations free, μ' = {p['contact.mu_bead']:g}, Ω = {p['vane.rpm']:g} rpm; "
                 f"mean of {n} packings, 95 % CI")
    ax.set_xlim(0, None)
    ax.set_ylim(0, None)
    ax.legend(loc="best", ncol=2)
    style.save(fig, "fig09")


if __name__ == "__main__":
    main()
