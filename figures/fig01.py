"""Fig. 1: the set-up at t = 0, the vane and the packing in 3-D (vane frame)."""
import numpy as np

import style
import vanedem_data as vd
from style import plt


def draw(ax, p, position, R):
    L, z0, z1 = p["vane.length"], p["vane.z_min"], p["vane.z_max"]
    vane = np.array([[0, 0, z0], [L, 0, z0], [L, 0, z1], [0, 0, z1], [0, 0, z0]])
    ax.plot(vane[:, 0] / R, vane[:, 1] / R, vane[:, 2] / R, color="0.3")
    ax.plot_surface(np.array([[0, L], [0, L]]) / R, np.zeros((2, 2)),
                    np.array([[z0, z0], [z1, z1]]) / R, color="0.6", alpha=0.25)
    ax.plot([0, 0], [0, 0], [z0 / R, z1 / R * 1.3], color="k", linestyle="--", linewidth=0.8)
    x, y, z = (position / R).T
    ax.scatter(x, y, z, c=z, cmap="viridis", s=2, depthshade=False)
    ax.set_xlabel("x / R (along the vane)")
    ax.set_ylabel("y / R")
    ax.set_zlabel("z / R")


def main():
    [(run, data)] = vd.figure_runs("fig01")
    R = data.radius
    position = data.snapshots["position"][0]
    fig = plt.figure(figsize=(9, 4))
    ax_all = fig.add_subplot(1, 2, 1, projection="3d")
    draw(ax_all, data, position, R)
    ax_all.set_box_aspect((3.3, 1.2, 1.3))
    ax_all.set_title(f"(a) vane Lp = {data['vane.length'] / R:.0f} R and the {len(position)} beads;"
                     " dashed: axis of rotation", fontsize=8)
    ax_zoom = fig.add_subplot(1, 2, 2, projection="3d")
    ax_zoom.scatter(*(position / R).T, c=position[:, 2] / R, cmap="viridis", s=6,
                    depthshade=True)
    span = (position.max(axis=0) - position.min(axis=0)) / R
    ax_zoom.set_box_aspect(tuple(span))
    ax_zoom.set_xlabel("x / R")
    ax_zoom.set_ylabel("y / R")
    ax_zoom.set_zlabel("z / R")
    ax_zoom.set_title(f"(b) the packing at t = 0, seed {data['particles.seed']}, "
                      f"R = {R * 1e3:g} mm; colour: height z", fontsize=8)
    for ax in (ax_all, ax_zoom):
        ax.view_init(elev=22, azim=-60)
    style.save(fig, "fig01")


if __name__ == "__main__":
    main()
