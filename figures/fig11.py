"""Fig. 11: share of sliding bead-bead contacts, cumulated in time, vs μ, per radial bin."""
import numpy as np

import style
import vanedem_data as vd
from style import plt


def main():
    runs = sorted(vd.figure_runs("fig11"), key=lambda rd: rd[0].value("contact.mu_wall"))
    mu = np.array([r.value("contact.mu_wall") for r, _ in runs])
    share = np.array([vd.sliding_share_per_bin(d) for _, d in runs])   # [μ, bin]
    p = runs[0][1]
    bins = share.shape[1]
    edges = np.linspace(0, p["vane.length"] / p["particles.radius"], bins + 1)
    fig, ax = plt.subplots()
    for b, colour in enumerate(style.ordered_colours(bins)):
        ax.plot(mu, 100 * share[:, b], marker="o", color=colour,
                label=f"x ∈ [{edges[b]:.0f} R, {edges[b + 1]:.0f} R)")
    ax.set_xlabel("bead/vane friction μ")
    ax.set_ylabel("sliding bead-bead contacts (% of contacts, cumulated in time)")
    ax.set_title(f"Ω = {p['vane.rpm']:g} rpm, μ' = {p['contact.mu_bead']:g}, rotations free")
    ax.set_ylim(0, None)
    ax.legend(loc="best", title="radial bin of the contact")
    style.save(fig, "fig11")


if __name__ == "__main__":
    main()
