"""Fig. 7 (measured in place of the paper's schematic): mean spin velocity Rθ̇ per layer near
the vane, with the mean radial velocity ẋ per layer, for μ = 0.1 and μ = 0.8."""
import numpy as np

import style
import vanedem_data as vd
from style import plt


def main():
    runs = sorted(vd.figure_runs("fig07"), key=lambda rd: rd[0].value("contact.mu_wall"))
    fig, ax = plt.subplots()
    for (run, data), colour in zip(runs, ["C0", "C3"]):
        prof = vd.spin_profile(data)
        y = 2 * np.arange(len(prof["spin"])) + 1
        mu = run.value("contact.mu_wall")
        ax.errorbar(prof["spin"], y, xerr=prof["spin_err"], color=colour, marker="o",
                    capsize=2, label=rf"μ = {mu:g}: $R\dot\theta$")
        ax.plot(prof["vx"], y, color=colour, marker="^", linestyle="--", markerfacecolor="none",
                label=rf"μ = {mu:g}: $\dot x$")
    ax.axvline(0, color="k", linewidth=0.5)
    ax.set_xlabel(r"mean velocity (m/s): spin $R\dot\theta = -R(\omega_z - \Omega)$, radial $\dot x$")
    ax.set_ylabel("layer centre y / R (layers 2 R thick, vane at y = 0)")
    lo, hi = vd.SPIN_WINDOW
    p = runs[0][1]
    ax.set_title(f"beads on the vane's span, Ωt ∈ [{lo:g}, {hi:g}] rad; "
                 f"μ' = {p['contact.mu_bead']:g}, Ω = {p['vane.rpm']:g} rpm", fontsize=8)
    ax.legend(loc="best")
    style.save(fig, "fig07")


if __name__ == "__main__":
    main()
