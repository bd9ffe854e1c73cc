"""Fig. 4: inertial numbers J and J' vs Ωt on the slab x = 33 R (μ = 0.1, 500 rpm), and the
ratio of the traction and shear rates (∂Vx/∂x)/(∂Vx/∂y) at 500 and 700 rpm (claim C9)."""
import coarse_graining as cg
import style
import vanedem_data as vd
from fig03 import plot_layers
from style import plt


def main():
    runs = vd.figure_runs("fig04")
    rpms = sorted({r.value("vane.rpm") for r, _ in runs})
    by_rpm = {rpm: cg.ensemble_inertial([(r, d) for r, d in runs if r.value("vane.rpm") == rpm])
              for rpm in rpms}
    h = by_rpm[500] if 500 in by_rpm else by_rpm[rpms[0]]
    p = runs[0][1]
    fig, (ax_j, ax_jp, ax_ratio) = plt.subplots(1, 3, figsize=(11, 3.4))
    plot_layers(ax_j, h["theta"][0], h["J"], r"inertial number $J$")
    plot_layers(ax_jp, h["theta"][0], h["Jp"], r"inertial number $J'$")
    for ax in (ax_j, ax_jp):
        ax.legend(loc="best")
    ax_j.set_title(f"(a) J, Ω = 500 rpm, μ = {p['contact.mu_wall']:g}, μ' = {p['contact.mu_bead']:g}")
    ax_jp.set_title("(b) J', Ω = 500 rpm")
    for rpm, colour in zip(rpms, style.ordered_colours(len(rpms))):
        ratio, _, _ = cg.traction_shear_ratio(by_rpm[rpm])
        ax_ratio.plot(by_rpm[rpm]["theta"][0], ratio, marker=".", color=colour, label=f"Ω = {rpm:g} rpm")
    ax_ratio.axhline(5, color="0.5", linestyle=":", linewidth=0.8, label="ratio 5 (paper, > 600 rpm)")
    ax_ratio.set_ylim(-2, 12)
    ax_ratio.axhline(0, color="k", linewidth=0.5)
    ax_ratio.set_xlabel(r"angular displacement $\Omega t$ (rad)")
    ax_ratio.set_ylabel(r"$(\partial V_x/\partial x) / (\partial V_x/\partial y)$")
    ax_ratio.set_title("(c) traction / shear rate, layers y = R … 7 R")
    ax_ratio.legend(loc="best")
    fig.suptitle(f"slab x = {cg.SLAB_X:g} R, mean of {len(runs) // len(rpms)} packings", fontsize=9)
    style.save(fig, "fig04")


if __name__ == "__main__":
    main()
