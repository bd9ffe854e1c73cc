"""Fig. 2: top views of the flow in the vane frame (the vane is y = 0) at four angular
displacements Ωt, beads shaded by their initial layer (distance from the vane at t = 0, layers
2 R thick)."""
import numpy as np
from matplotlib.collections import EllipseCollection

import style
import vanedem_data as vd
from style import plt

ANGLES = (0.0, 0.5, 1.0, 1.5)   # rad


def main():
    [(run, data)] = vd.figure_runs("fig02")
    s, R, omega = data.snapshots, data.radius, data.omega
    layer = s["initial_layer"]
    fig, axes = plt.subplots(len(ANGLES), 1, figsize=(8, 9), layout="constrained")
    for ax, angle in zip(axes, ANGLES):
        k = data.snapshot_index(angle / omega)
        keep = s["left_vane"][k] == 0
        xy = s["position"][k, keep, :2] / R
        beads = EllipseCollection(2, 2, 0, units="xy", offsets=xy, offset_transform=ax.transData,
                                  cmap="Greys", edgecolors="k", linewidths=0.15)
        beads.set_array(layer[keep].astype(float))
        beads.set_clim(-1, layer.max())
        ax.add_collection(beads)
        ax.axhline(0, color="C3", linewidth=2)
        ax.set_xlim(min(0, xy[:, 0].min() - 2), xy[:, 0].max() + 2)
        ax.set_ylim(-1, max(xy[:, 1].max() + 2, 8))
        ax.set_aspect("equal")
        ax.set_title(f"Ωt = {omega * s['time'][k]:.2f} rad (t = {1e3 * s['time'][k]:.1f} ms), "
                     f"{keep.sum()} beads on the vane", fontsize=8)
        ax.set_ylabel("y / R")
        ax.grid(False)
    axes[-1].set_xlabel("x / R (along the vane; the vane, red, is y = 0)")
    fig.suptitle(f"μ = {data['contact.mu_wall']:g}, μ' = {data['contact.mu_bead']:g}, "
                 f"Ω = {data['vane.rpm']:g} rpm; grey level: layer at t = 0 "
                 f"(white: touching the vane, black: layer {layer.max()}, y ≈ {2 * layer.max() + 1} R)",
                 fontsize=9)
    style.save(fig, "fig02")


if __name__ == "__main__":
    main()
