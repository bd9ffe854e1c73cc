"""Fig. 2: top views of the flow (lab frame) at four angular displacements Ωt, beads shaded by
their initial layer (distance from the vane at t = 0, layers 2 R thick)."""
import numpy as np
from matplotlib.collections import EllipseCollection

import style
import vanedem_data as vd
from style import plt

ANGLES = (0.0, 0.8, 1.6, 2.4)   # rad


def main():
    [(run, data)] = vd.figure_runs("fig02")
    s, R, omega = data.snapshots, data.radius, data.omega
    layer = vd.layer_index(s["initial_position"][:, 1], R)
    fig, axes = plt.subplots(2, 2, figsize=(8, 7.4), layout="constrained")
    for ax, angle in zip(axes.flat, ANGLES):
        k = data.snapshot_index(angle / omega)
        theta = omega * s["time"][k]
        x, y = s["position"][k, :, 0], s["position"][k, :, 1]
        X = x * np.cos(theta) - y * np.sin(theta)
        Y = x * np.sin(theta) + y * np.cos(theta)
        keep = s["left_vane"][k] == 0
        beads = EllipseCollection(2 * R, 2 * R, 0, units="xy", offsets=np.column_stack([X, Y])[keep],
                                  offset_transform=ax.transData, cmap="Greys", edgecolors="k",
                                  linewidths=0.1)
        beads.set_array(layer[keep].astype(float))
        beads.set_clim(-1, layer.max())
        ax.add_collection(beads)
        L = data["vane.length"]
        ax.plot([0, L * np.cos(theta)], [0, L * np.sin(theta)], color="C3", linewidth=2,
                label="vane")
        ax.plot(0, 0, "k+")
        lo = np.minimum(np.array([X[keep].min(), Y[keep].min()]), 0) - 5 * R
        hi = np.array([X[keep].max(), Y[keep].max()]) + 5 * R
        size = max(hi - lo)
        ax.set_xlim(lo[0], lo[0] + size)
        ax.set_ylim(lo[1], lo[1] + size)
        ax.set_aspect("equal")
        ax.set_title(f"Ωt = {theta:.2f} rad (t = {1e3 * s['time'][k]:.0f} ms), "
                     f"{keep.sum()} beads on the vane")
        ax.set_xlabel("X (m, lab frame)")
        ax.set_ylabel("Y (m)")
    fig.suptitle(f"μ = {data['contact.mu_wall']:g}, μ' = {data['contact.mu_bead']:g}, "
                 f"Ω = {data['vane.rpm']:g} rpm; grey level: initial layer "
                 f"(white: touching the vane at t = 0, black: layer {layer.max()})", fontsize=9)
    style.save(fig, "fig02")


if __name__ == "__main__":
    main()
