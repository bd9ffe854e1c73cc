"""A picture of one snapshot of a run through ParaView, without its window (docs/paraview.md):
the beads as Point Gaussian spheres coloured by a point array, the vanes as a translucent surface.

    pvbatch tools/paraview_shot.py OUT.xmf -o shot.png [--step K | --time T] [--color layer]
    xvfb-run -a pvbatch tools/paraview_shot.py ...     on a machine without a display

The same pipeline as the GUI steps of docs/paraview.md; a starting point for scripted movies.
"""
import argparse
import os
import sys

from paraview.simple import (ColorBy, ExtractBlock, GetActiveViewOrCreate, GetColorTransferFunction,
                             SaveScreenshot, Show, Xdmf3ReaderT)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("xmf", help="the run's .xmf (beside its .h5)")
    p.add_argument("-o", "--output", default="shot.png")
    p.add_argument("--step", type=int, help="snapshot index (default: the last)")
    p.add_argument("--time", type=float, help="time (s): the nearest snapshot")
    p.add_argument("--color", default="layer",
                   help="point array: layer, z_layer, on_vane, left_vane, id, velocity, spin")
    p.add_argument("--size", default="1200x500", help="image size WxH in pixels")
    args = p.parse_args()

    reader = Xdmf3ReaderT(FileName=[os.path.abspath(args.xmf)])  # an absolute path: see docs
    reader.UpdatePipelineInformation()
    times = list(reader.TimestepValues)
    k = len(times) - 1 if args.step is None else args.step
    if args.time is not None:
        k = min(range(len(times)), key=lambda i: abs(times[i] - args.time))
    t = times[k]

    beads = ExtractBlock(Input=reader, Selectors=["/Root/beads"])
    vanes = ExtractBlock(Input=reader, Selectors=["/Root/vanes"])
    width, height = (int(v) for v in args.size.split("x"))
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [width, height]
    view.ViewTime = t
    beads.UpdatePipeline(t)

    shown = Show(beads, view)
    shown.SetRepresentationType("Point Gaussian")
    shown.ShaderPreset = "Sphere"
    shown.GaussianRadius = 0.003  # R; one sphere per bead
    ColorBy(shown, ("POINTS", args.color))
    GetColorTransferFunction(args.color)
    shown.RescaleTransferFunctionToDataRange(True, False)
    shown.SetScalarBarVisibility(view, True)

    wall = Show(vanes, view)
    wall.ColorArrayName = [None, ""]
    wall.DiffuseColor = wall.AmbientColor = [0.85, 0.3, 0.3]
    wall.Opacity = 0.35

    # From above (a top view, as fig. 2: x to the right, y up, the vane the line y = 0), framed on
    # the beads.
    b = beads.GetDataInformation().GetBounds()
    view.CameraFocalPoint = [0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.0]
    view.CameraPosition = [0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 10.0]
    view.CameraViewUp = [0, 1, 0]
    view.CameraParallelProjection = 1
    view.CameraParallelScale = 0.7 * max(b[3] - min(b[2], 0.0), (b[1] - b[0]) * height / width)
    SaveScreenshot(args.output, view, ImageResolution=[width, height])
    print(f"wrote {args.output}: snapshot {k}, t = {t:.6g} s, coloured by {args.color}")
    sys.stdout.flush()
    os._exit(0)  # ParaView's teardown under Xvfb may abort after the picture is written


if __name__ == "__main__":
    main()
