"""Fig. 10: mean effective friction vs the tangential stiffness Kt at μ = 0.4."""
import numpy as np

import stats
import style
import vanedem_data as vd
from style import plt


def main():
    runs = vd.figure_runs("fig10")
    groups = vd.ensemble(runs, ["contact.kt"], vd.run_mu_eff)
    kt = np.array([k[0] for k in groups])
    mean, half = np.array([stats.mean_ci(v)[:2] for v in groups.values()]).T
    n = max(len(v) for v in groups.values())
    p = runs[0][1]
    kn = p["contact.kn"]
    fig, ax = plt.subplots()
    ax.errorbar(kt / 1e3, mean, yerr=half, capsize=2, **style.FREE_STYLE,
                label=f"rotations free, mean of {n} packings, 95 % CI")
    ax.axhline(p["contact.mu_wall"], color="0.5", linestyle=":", linewidth=0.8,
               label=f"μ = {p['contact.mu_wall']:g}")
    default = 2 * (1 - p["contact.poisson"]) / (2 - p["contact.poisson"]) * kn
    ax.axvline(default / 1e3, color="0.7", linewidth=0.8,
               label=f"default Kt = 2(1−ν)/(2−ν) Kn = {default / 1e3:.1f} kN/m")
    ax.set_xlabel(r"tangential stiffness $K_t$ (kN/m)")
    ax.set_ylabel(r"mean effective friction $\mu_\mathrm{eff}$")
    ax.set_title(f"μ = {p['contact.mu_wall']:g}, μ' = {p['contact.mu_bead']:g}, "
                 f"Kn = {kn / 1e3:g} kN/m, Ω = {p['vane.rpm']:g} rpm")
    ax.set_xlim(0, None)
    ax.set_ylim(0, None)
    ax.legend(loc="lower right")
    top = ax.secondary_xaxis("top", functions=(lambda k: k * 1e3 / kn, lambda r: r * kn / 1e3))
    top.set_xlabel(r"$K_t / K_n$")
    style.save(fig, "fig10")


if __name__ == "__main__":
    main()
