"""Fig. 8: mean effective friction vs bead/vane friction μ, rotations free and blocked
(ensemble over packings, 95 % intervals), with the piecewise-linear fit of the free runs.

Two readings of the friction at the wall: SPEC's μeff = Σ|T| / ΣN (Eq. 7, the magnitudes of the
tangential forces added) and the net friction |ΣT⃗| / ΣN (the magnitude of their vector sum), drawn
for the free rotations when the run files hold the vector sum (probe_sum_Tx, probe_sum_Tz)."""
import sys

import numpy as np

import stats
import style
import vanedem_data as vd
from style import plt


def draw(ax, runs, measure, colour, look, label, fit_label=None):
    """Ensemble means with 95 % intervals of `measure` per μ; with fit_label, the two-segment
    fit over every run. Returns the fit (or None)."""
    groups = vd.ensemble(runs, ["contact.mu_wall"], measure)
    mu = np.array([k[0] for k in groups])
    mean, half = np.array([stats.mean_ci(v)[:2] for v in groups.values()]).T
    n = max(len(v) for v in groups.values())
    ax.errorbar(mu, mean, yerr=half, capsize=2, label=f"{label} (mean of {n}, 95 % CI)",
                color=colour, **look)
    if fit_label is None or len(mu) < 4:
        return None
    x = np.concatenate([[k[0]] * len(v) for k, v in groups.items()])
    y = np.concatenate(list(groups.values()))
    fit = stats.knee_fit(x, y)
    grid = np.linspace(0, mu.max(), 200)
    ax.plot(grid, fit(grid), color=colour, alpha=0.5, linewidth=0.8,
            label=f"{fit_label}: μ* = {fit.knee:.2f}, {fit.plateau:.3f} at μ*")
    return fit


# legend entries in this order (by the start of their labels)
LEGEND_ORDER = ["rotations free, Σ", "two-segment fit of Σ", "rotations free, |",
                "two-segment fit of |", "rotations blocked", "one bead", "= μ"]


def main():
    runs = vd.figure_runs("fig08")
    free = [(r, d) for r, d in runs if r.value("run.rotations") is True]
    blocked = [(r, d) for r, d in runs if r.value("run.rotations") is False]
    fig, ax = plt.subplots(figsize=(5.4, 4.0))
    draw(ax, free, vd.run_mu_eff, "C0", style.FREE_STYLE,
         "rotations free, Σ|T|/ΣN (SPEC Eq. 7)", "two-segment fit of Σ|T|/ΣN")
    draw(ax, blocked, vd.run_mu_eff, "C3", style.BLOCKED_STYLE, "rotations blocked, Σ|T|/ΣN")
    lacking = [str(d.path) for _, d in free if not vd.has_net_friction(d)]
    if lacking:
        print(f"fig08: no net-friction curve, {len(lacking)} run files lack probe_sum_Tx/Tz "
              f"(made by an older engine; `make fig08` remakes them), e.g. {lacking[0]}",
              file=sys.stderr)
    else:
        draw(ax, free, vd.run_net_friction, "C2", style.NET_STYLE,
             "rotations free, |ΣT|/ΣN (net)", "two-segment fit of |ΣT|/ΣN")
    single = 1 / (7 * np.sqrt(5 / 7))
    ax.axhline(single, color="C3", linestyle=":", linewidth=0.8,
               label=f"one bead rolling without sliding: T/N = {single:.3f}")
    top = max(ax.get_xlim()[1], 0.85)
    ax.plot([0, top], [0, top], color="0.5", linewidth=0.8, linestyle=":", label="= μ")
    p = runs[0][1]
    ax.set_xlabel("bead/vane friction μ")
    ax.set_ylabel(r"mean friction at the vane, $\Sigma_t \Sigma |T| \,/\, \Sigma_t \Sigma N$ "
                  r"or $|\Sigma_t \Sigma \vec T| \,/\, \Sigma_t \Sigma N$")
    ax.set_title(f"μ' = {p['contact.mu_bead']:g}, Ω = {p['vane.rpm']:g} rpm, "
                 f"probe x = {p['probe.x_center'] / p.radius:g} R")
    ax.set_xlim(0, top)
    ax.set_ylim(0, None)
    handles, labels = ax.get_legend_handles_labels()
    order = sorted(range(len(labels)), key=lambda i: LEGEND_ORDER.index(
        next(k for k in LEGEND_ORDER if labels[i].startswith(k))))
    ax.legend([handles[i] for i in order], [labels[i] for i in order], loc="upper left")
    style.save(fig, "fig08")


if __name__ == "__main__":
    main()
