"""Fig. 8: mean effective friction μeff vs bead/vane friction μ, rotations free and blocked
(ensemble over packings, 95 % intervals), with the piecewise-linear fit of the free runs."""
import numpy as np

import stats
import style
import vanedem_data as vd
from style import plt


def main():
    runs = vd.figure_runs("fig08")
    fig, ax = plt.subplots()
    for free, look, label in [(True, style.FREE_STYLE, "rotations free"),
                              (False, style.BLOCKED_STYLE, "rotations blocked")]:
        chosen = [(r, d) for r, d in runs if r.value("run.rotations") is free]
        groups = vd.ensemble(chosen, ["contact.mu_wall"], vd.run_mu_eff)
        mu = np.array([k[0] for k in groups])
        mean, half = np.array([stats.mean_ci(v)[:2] for v in groups.values()]).T
        n = max(len(v) for v in groups.values())
        ax.errorbar(mu, mean, yerr=half, capsize=2, label=f"{label} (mean of {n}, 95 % CI)",
                    color="C0" if free else "C3", **look)
        if free and len(mu) >= 4:
            x = np.concatenate([[k[0]] * len(v) for k, v in groups.items()])
            y = np.concatenate(list(groups.values()))
            fit = stats.knee_fit(x, y)
            grid = np.linspace(0, mu.max(), 200)
            ax.plot(grid, fit(grid), color="C0", alpha=0.5, linewidth=0.8,
                    label=f"piecewise-linear fit, μ* = {fit.knee:.2f}")
    single = 1 / (7 * np.sqrt(5 / 7))
    ax.axhline(single, color="C3", linestyle=":", linewidth=0.8,
               label=f"one bead rolling without sliding: T/N = {single:.3f}")
    top = max(ax.get_xlim()[1], 0.85)
    ax.plot([0, top], [0, top], color="0.5", linewidth=0.8, linestyle=":", label="μeff = μ")
    p = runs[0][1]
    ax.set_xlabel("bead/vane friction μ")
    ax.set_ylabel(r"mean effective friction $\mu_\mathrm{eff} = \Sigma T / \Sigma N$")
    ax.set_title(f"μ' = {p['contact.mu_bead']:g}, Ω = {p['vane.rpm']:g} rpm, probe x = 50 R")
    ax.set_xlim(0, top)
    ax.set_ylim(0, None)
    ax.legend(loc="upper left")
    style.save(fig, "fig08")


if __name__ == "__main__":
    main()
