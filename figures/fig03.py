"""Fig. 3: inertial number I vs angular displacement Ωt on the slab x = 33 R, layers y = R, 3 R,
5 R, 7 R (μ = 0.1, ensemble mean over packings)."""
import numpy as np

import coarse_graining as cg
import style
import vanedem_data as vd
from style import plt


def plot_layers(ax, theta, values, label):
    """Mean over the ensemble of a [seeds, K, L] quantity, one line per layer; the y range
    follows the 2-98 % range of the values so that a stray point does not flatten the rest."""
    means = cg.finite_mean(values, axis=0)
    for i, (y, colour) in enumerate(zip(cg.LAYER_Y, style.ordered_colours(len(cg.LAYER_Y)))):
        ax.plot(theta, means[:, i], marker=".", color=colour, label=f"y = {y:g} R")
    finite = means[np.isfinite(means)]
    if finite.size:
        lo, hi = np.percentile(finite, [2, 98])
        pad = 0.15 * (hi - lo)
        ax.set_ylim(min(lo - pad, 0), hi + pad)
    ax.axhline(0, color="k", linewidth=0.5)
    ax.set_xlabel(r"angular displacement $\Omega t$ (rad)")
    ax.set_ylabel(label)


def main():
    runs = vd.figure_runs("fig03")
    h = cg.ensemble_inertial(runs)
    p = runs[0][1]
    fig, ax = plt.subplots()
    plot_layers(ax, h["theta"][0], h["I"], r"inertial number $I$")
    ax.axhline(0.01, color="0.5", linestyle=":", linewidth=0.8, label="I = 0.01 (paper)")
    ax.set_title(f"x = {cg.SLAB_X:g} R, μ = {p['contact.mu_wall']:g}, μ' = {p['contact.mu_bead']:g}, "
                 f"Ω = {p['vane.rpm']:g} rpm; mean of {len(runs)} packings")
    ax.legend(loc="best")
    style.save(fig, "fig03")


if __name__ == "__main__":
    main()
