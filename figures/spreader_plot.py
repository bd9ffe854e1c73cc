"""Beyond the paper: where the beads land. For each run of experiments/spreader.toml, the beads'
exit at the vane tips (/exit) and their flight from a disc 0.8 m above the ground, with air drag,
as a 2-D histogram on the ground; beside it the horizontal exit angles.
Writes figures/out/spreader.png and .pdf."""
from __future__ import annotations

import numpy as np

import style  # noqa: F401  (the shared matplotlib style, Agg backend)
import matplotlib.pyplot as plt

import spreader
import sweeps
import vanedem_data

DISC_HEIGHT = 0.8  # m above the ground


def main() -> None:
    runs = sweeps.runs("spreader")
    fig, axes = plt.subplots(2, len(runs), figsize=(3.0 * len(runs), 5.6), squeeze=False)
    landed = []
    for run in runs:
        position, velocity, radius, mass = spreader.exits(vanedem_data.run_path(run))
        xy, _ = spreader.landing(position, velocity, ground_z=-DISC_HEIGHT,
                                 drag_per_mass=spreader.drag_per_mass(radius, mass), dt=2e-4)
        landed.append((position, velocity, xy))
    extent = 1.1 * max([np.percentile(np.abs(xy), 99.5) for _, _, xy in landed if len(xy)] or [1.0])  # m
    for column, (run, (position, velocity, xy)) in enumerate(zip(runs, landed)):
        ax = axes[0, column]
        ax.grid(False)
        ax.hist2d(xy[:, 0], xy[:, 1], bins=60, range=[[-extent, extent], [-extent, extent]], cmap="viridis",
                  cmin=1)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_title(f"{run.value('vane.rpm'):g} rpm, pitch {run.value('vane.pitch_deg'):g}°: "
                     f"{len(xy)} beads\nmean distance {np.mean(np.hypot(xy[:, 0], xy[:, 1])):.1f} m")
        v_rtz = np.stack([np.einsum("ij,ij->i", velocity, _radial(position)),
                          np.einsum("ij,ij->i", velocity, _tangential(position))], axis=1)
        angle = np.degrees(np.arctan2(v_rtz[:, 1], v_rtz[:, 0]))
        speed = np.linalg.norm(velocity, axis=1)
        ax = axes[1, column]
        ax.hist(angle, bins=40, color="C0")
        ax.set_xlabel("horizontal exit angle from radial (°)")
        ax.set_ylabel("beads")
        ax.set_title(f"exit speed {np.median(speed):.1f} m/s (median)")
    fig.suptitle(f"Landing on the ground {DISC_HEIGHT} m below the disc (μ = 0.2, disc μ = 0.3, air drag C_d = 0.47)")
    fig.tight_layout()
    out = vanedem_data.out_dir()
    fig.savefig(out / "spreader.png")
    fig.savefig(out / "spreader.pdf")


def _radial(p):
    r = np.hypot(p[:, 0], p[:, 1])
    return np.stack([p[:, 0] / r, p[:, 1] / r, np.zeros_like(r)], axis=1)


def _tangential(p):
    u = _radial(p)
    return np.stack([-u[:, 1], u[:, 0], np.zeros_like(u[:, 0])], axis=1)


if __name__ == "__main__":
    main()
