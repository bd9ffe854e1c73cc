#!/usr/bin/python3
"""Writes the vane as an ASCII STL mesh for LIGGGHTS: the rectangle x in [0, L], z in [zmin, zmax]
in the plane y = 0 (vane frame = lab frame at t = 0), as two triangles with normal +y.

Usage: vane_stl.py OUT.stl [--length 0.99] [--zmin -0.24] [--zmax 0.15] [--nx 1 --nz 1]
(metres; SPEC section 1)
"""
import argparse


def write_stl(path, length, zmin, zmax, nx=1, nz=1):
    """nx * nz rectangles, two triangles each (a finer mesh only speeds up LIGGGHTS' binning of
    the triangles: the surface is the same plane rectangle)."""
    xs = [length * i / nx for i in range(nx + 1)]
    zs = [zmin + (zmax - zmin) * k / nz for k in range(nz + 1)]
    with open(path, "w") as f:
        f.write("solid vane\n")
        for i in range(nx):
            for k in range(nz):
                a, b = (xs[i], 0.0, zs[k]), (xs[i + 1], 0.0, zs[k])
                c, d = (xs[i + 1], 0.0, zs[k + 1]), (xs[i], 0.0, zs[k + 1])
                for tri in ((a, c, b), (a, d, c)):   # counter-clockwise seen from +y: normal +y
                    f.write("  facet normal 0 1 0\n    outer loop\n")
                    for v in tri:
                        f.write(f"      vertex {v[0]:.17g} {v[1]:.17g} {v[2]:.17g}\n")
                    f.write("    endloop\n  endfacet\n")
        f.write("endsolid vane\n")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("out")
    ap.add_argument("--length", type=float, default=0.99)
    ap.add_argument("--zmin", type=float, default=-0.24)
    ap.add_argument("--zmax", type=float, default=0.15)
    ap.add_argument("--nx", type=int, default=1, help="subdivisions along x")
    ap.add_argument("--nz", type=int, default=1, help="subdivisions along z")
    a = ap.parse_args()
    write_stl(a.out, a.length, a.zmin, a.zmax, a.nx, a.nz)
