"""Fig. 5: effective friction μeff(t) = Σ|T|/ΣN (SPEC Eq. 7) in the probe, μ = 0.1 … 0.5
(one packing)."""
import numpy as np

import style
import vanedem_data as vd
from style import plt


def main():
    runs = sorted(vd.figure_runs("fig05"), key=lambda rd: rd[0].value("contact.mu_wall"))
    fig, ax = plt.subplots()
    colours = style.ordered_colours(len(runs))
    for (run, data), colour in zip(runs, colours):
        mu = run.value("contact.mu_wall")
        time, mu_t, populated = vd.mu_eff_series(data)
        rel_std, rel_max, rel_fast = vd.relative_fluctuation(mu_t, populated)
        ax.plot(time[populated] * 1e3, mu_t[populated], color=colour,
                label=f"μ = {mu:g}: σ {100 * rel_std:.0f} %, max {100 * rel_max:.0f} %, "
                      f"fast σ {100 * rel_fast:.1f} %")
        ax.plot(time * 1e3, np.where(populated, np.nan, mu_t), color=colour, alpha=0.25,
                linewidth=0.6)
    p = runs[0][1]
    ax.set_xlabel("time t (ms)")
    ax.set_ylabel(r"effective friction $\mu_\mathrm{eff}(t) = \Sigma |T| / \Sigma N$")
    ax.set_title(f"probe x = {p['probe.x_center'] / p.radius:g} R, 1 ms blocks; μ' = {p['contact.mu_bead']:g}, "
                 f"Ω = {p['vane.rpm']:g} rpm; faint: probe under a quarter full", fontsize=8)
    ax.set_ylim(0, 0.65)
    ax.legend(loc="upper right", title="relative to the mean (fast: about a 5 ms moving mean)",
              title_fontsize=7)
    style.save(fig, "fig05")


if __name__ == "__main__":
    main()
