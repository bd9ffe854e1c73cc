"""Fig. 6: spin velocity Rθ̇ = −R(ω_z − Ω) of tracked beads vs time, for μ = 0.1 and 0.8:
beads of the first layer (touching the vane) and beads changing layer (reaching the vane)."""
import numpy as np

import style
import vanedem_data as vd
from style import plt

SHOWN = 3  # beads drawn per group


def main():
    runs = sorted(vd.figure_runs("fig06"), key=lambda rd: rd[0].value("contact.mu_wall"))
    fig, axes = plt.subplots(1, len(runs), figsize=(4.5 * len(runs), 3.6), sharey=True)
    for ax, (run, data) in zip(np.atleast_1d(axes), runs):
        g = vd.spin_groups(data)
        t = g["tracks"]["time"] * 1e3
        spin = g["tracks"]["spin"]
        for n, bead in enumerate(g["first"][:SHOWN]):
            ax.plot(t, spin[:, bead], color="C0", linewidth=0.8,
                    label=f"first layer ({len(g['first'])} beads), "
                          f"mean {g['first_mean_spin']:+.2f} m/s" if n == 0 else None)
        for n, (bead, k) in enumerate(zip(g["changing"][:SHOWN], g["arrival"][:SHOWN])):
            ax.plot(t, spin[:, bead], color="C3", linewidth=0.8,
                    label=f"changing layer ({len(g['changing'])} beads), mean "
                          f"{g['changing_mean_spin']:+.2f} m/s before arrival" if n == 0 else None)
            ax.plot(t[k], spin[k, bead], "o", color="C3", markersize=3)
        ax.axhline(0, color="k", linewidth=0.5)
        ax.set_xlabel("time t (ms)")
        ax.set_title(f"μ = {run.value('contact.mu_wall'):g}, μ' = {data['contact.mu_bead']:g}, "
                     f"Ω = {data['vane.rpm']:g} rpm")
        ax.legend(loc="best")
    np.atleast_1d(axes)[0].set_ylabel(r"spin velocity $R\dot\theta = -R(\omega_z - \Omega)$ (m/s)")
    fig.suptitle(r"tracked beads; dot: arrival on the vane; $R\dot\theta = \dot x$ is rolling "
                 "without sliding", fontsize=9)
    style.save(fig, "fig06")


if __name__ == "__main__":
    main()
