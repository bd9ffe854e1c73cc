"""Fig. 2 as an animation: the top view of the flow in the vane frame (the vane is y = 0) at every
snapshot, beads shaded by their initial layer (distance from the vane at t = 0, layers 2 R thick),
as in figures/fig02.py. The view widens as the flow spreads along the vane.

    figures/fig02_anim.py                      the fig02 run -> figures/out/fig02.gif
    figures/fig02_anim.py RUN.h5 -o OUT.gif    any run with snapshots (.mp4 with Debian's ffmpeg)
"""
import argparse
import sys
from pathlib import Path

import numpy as np
from matplotlib import animation
from matplotlib.collections import EllipseCollection

import style
import vanedem_data as vd
from style import plt


def frames(data):
    """Per snapshot: the beads still on the vane (x/R, y/R), their layers, the title, and the
    limits of the view: x only grows (the flow spreads), y only shrinks (it thins)."""
    s, R, omega = data.snapshots, data.radius, data.omega
    layer = s["initial_layer"]
    out = []
    for k, t in enumerate(s["time"]):
        keep = s["left_vane"][k] == 0
        xy = s["position"][k, keep, :2] / R
        out.append({"xy": xy, "layer": layer[keep],
                    "x_hi": float(xy[:, 0].max()) + 4 if len(xy) else 0.0,
                    "y_hi": float(xy[:, 1].max()) + 2 if len(xy) else 0.0,
                    "title": f"Ωt = {omega * t:.2f} rad (t = {1e3 * t:.1f} ms), {keep.sum()} beads on the vane"})
    x_hi, y_hi = 40.0, 6.0
    for f in out:
        x_hi = f["x_hi"] = max(x_hi, f["x_hi"])
    for f in reversed(out):
        y_hi = f["y_hi"] = max(y_hi, f["y_hi"])
    return out


def animate(data, out: Path, fps: float) -> None:
    s, R = data.snapshots, data.radius
    layer_max = int(s["initial_layer"].max())
    all_frames = frames(data)

    fig, ax = plt.subplots(figsize=(10, 3.4), dpi=90)
    fig.subplots_adjust(left=0.07, right=0.98, bottom=0.2, top=0.8)
    fig.suptitle(f"μ = {data['contact.mu_wall']:g}, μ' = {data['contact.mu_bead']:g}, "
                 f"Ω = {data['vane.rpm']:g} rpm; grey level: layer at t = 0 "
                 f"(white: touching the vane, black: layer {layer_max})", fontsize=9)

    def draw(frame):
        ax.clear()
        beads = EllipseCollection(2, 2, 0, units="xy", offsets=frame["xy"], offset_transform=ax.transData,
                                  cmap="Greys", edgecolors="k", linewidths=0.15)
        beads.set_array(frame["layer"].astype(float))
        beads.set_clim(-1, layer_max)
        ax.add_collection(beads)
        ax.axhline(0, color="C3", linewidth=2)
        ax.set_xlim(-2, frame["x_hi"])
        ax.set_ylim(-1, frame["y_hi"])
        ax.set_aspect("equal", adjustable="box", anchor="C")
        ax.grid(False)
        ax.set_title(frame["title"], fontsize=8)
        ax.set_xlabel("x / R (along the vane; the vane, red, is y = 0)")
        ax.set_ylabel("y / R")
        return [beads]

    anim = animation.FuncAnimation(fig, draw, frames=all_frames, interval=1000 / fps, blit=False,
                                   save_count=len(all_frames))
    out.parent.mkdir(parents=True, exist_ok=True)
    if out.suffix == ".mp4":
        if not animation.writers.is_available("ffmpeg"):
            raise SystemExit("fig02_anim: .mp4 needs ffmpeg (Debian: apt-get install ffmpeg); or write a .gif")
        writer = animation.FFMpegWriter(fps=fps)
    else:
        try:
            import PIL  # noqa: F401
        except ImportError:
            raise SystemExit("fig02_anim: a .gif needs Pillow (Debian: apt-get install python3-pil)")
        writer = animation.PillowWriter(fps=fps)
    temp = out.with_name(out.stem + ".part" + out.suffix)  # complete files only
    anim.save(temp, writer=writer)
    temp.replace(out)
    plt.close(fig)
    print(f"wrote {out} ({len(all_frames)} frames)")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", nargs="?", help="a run file with snapshots (default: the fig02 run)")
    parser.add_argument("-o", "--output", help="output .gif or .mp4 (default: figures/out/fig02.gif)")
    parser.add_argument("--fps", type=float, default=8.0, help="frames (snapshots) per second")
    args = parser.parse_args(argv)
    if args.run:
        data = vd.RunData(args.run)
    else:
        [(_, data)] = vd.figure_runs("fig02")
    if not data.has_snapshots or len(data.snapshots["time"]) < 2:
        raise SystemExit(f"fig02_anim: {data.path}: fewer than two snapshots (output.snapshot_interval)")
    out = Path(args.output) if args.output else vd.out_dir() / "fig02.gif"
    animate(data, out, args.fps)


if __name__ == "__main__":
    main(sys.argv[1:])
