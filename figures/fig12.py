"""Fig. 12: Ef + Er when the beads' mean radial position reaches 166 R, vs μ, for several Ω,
rotations free and blocked; in joules and as a share of the vane's work W."""
import numpy as np

import claims
import style
import vanedem_data as vd
from style import plt


def main():
    runs = vd.figure_runs("fig12")
    rpms = sorted({r.value("vane.rpm") for r, _ in runs})
    colours = dict(zip(rpms, style.ordered_colours(len(rpms))))
    fig, (ax_j, ax_w) = plt.subplots(1, 2, figsize=(8.5, 3.6))
    for rpm in rpms:
        for free, look in [(True, style.FREE_STYLE), (False, style.BLOCKED_STYLE)]:
            chosen = sorted([(r, d) for r, d in runs if r.value("vane.rpm") == rpm
                             and r.value("run.rotations") is free],
                            key=lambda rd: rd[0].value("contact.mu_wall"))
            mu = [r.value("contact.mu_wall") for r, _ in chosen]
            joules, share = np.array([claims.energy_166R(d)[:2] for _, d in chosen]).T
            label = f"Ω = {rpm:g} rpm, rotations {'free' if free else 'blocked'}"
            ax_j.plot(mu, joules, color=colours[rpm], label=label, **look)
            ax_w.plot(mu, 100 * share, color=colours[rpm], label=label, **look)
    p = runs[0][1]
    for ax in (ax_j, ax_w):
        ax.set_xlabel("bead/vane friction μ")
        ax.set_ylim(0, None)
    ax_j.set_ylabel(r"$E_f + E_r$ at $\langle x\rangle$ = 166 R (J)")
    ax_w.set_ylabel(r"$(E_f + E_r) / W$ at $\langle x\rangle$ = 166 R (%)")
    ax_j.set_title(f"(a) μ' = {p['contact.mu_bead']:g}; blocked: Er = 0")
    ax_w.set_title("(b) share of the vane's work W")
    ax_w.legend(loc="best", fontsize=6.5)
    style.save(fig, "fig12")


if __name__ == "__main__":
    main()
