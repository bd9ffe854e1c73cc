#!/usr/bin/python3
"""Random packing of non-overlapping beads (SPEC section 2), written for all three codes.

Beads of radius R are placed one by one at uniformly random positions (random sequential
addition) with their centres in [box_min + R, box_max - R], rejecting any that would overlap a
bead already placed. The default box is the paper's x in [0, 33R], y in [0, 23R], z in [0, 26R]
(vane frame = lab frame at t = 0); --scale s multiplies every side by s (s**3 times the beads for
the same packing fraction).

Outputs (from one packing, so that the three codes start from the same state):
  PREFIX.csv   x,y,z in metres, for vanedem (`particles.file`)
  PREFIX.data  a LAMMPS-style data file, whose box is the decks' simulation domain (--domain) (atom_style sphere for LAMMPS, granular for LIGGGHTS:
               both read "id type diameter density x y z"); 2 atom types, beads are type 1
               (type 2 is the vane material in LIGGGHTS)

Usage: gen_packing.py [-n 1500] [--seed 1] [--scale 1] [--radius 0.003] [--density 1768] PREFIX
"""
import argparse
import math
import sys

import numpy as np


def place(n, lo, hi, radius, seed, max_tries_per_bead=20000):
    """Random sequential addition with a cell grid; returns an (n, 3) array of centres."""
    rng = np.random.default_rng(seed)
    lo = [float(v) + radius for v in lo]
    hi = [float(v) - radius for v in hi]
    if any(h < l for l, h in zip(lo, hi)):
        sys.exit("gen_packing: box smaller than one bead")
    d2 = (2.0 * radius) ** 2 * (1.0 + 1e-9)   # a hair of clearance: no overlap in any code
    cell = 2.0 * radius
    dims = [max(1, int(math.floor((h - l) / cell)) + 1) for l, h in zip(lo, hi)]
    grid = {}
    pos = []
    tries = 0
    span = [h - l for l, h in zip(lo, hi)]
    while len(pos) < n:
        cand = rng.random((8192, 3)).tolist()
        for u in cand:
            tries += 1
            if tries > max_tries_per_bead * n:
                sys.exit(f"gen_packing: could not place {n} beads (placed {len(pos)}); box too small")
            px, py, pz = lo[0] + u[0] * span[0], lo[1] + u[1] * span[1], lo[2] + u[2] * span[2]
            ci, cj, ck = int((px - lo[0]) / cell), int((py - lo[1]) / cell), int((pz - lo[2]) / cell)
            ok = True
            for i in range(max(ci - 1, 0), min(ci + 2, dims[0])):
                for j in range(max(cj - 1, 0), min(cj + 2, dims[1])):
                    for k in range(max(ck - 1, 0), min(ck + 2, dims[2])):
                        for (qx, qy, qz) in grid.get((i, j, k), ()):
                            if (qx - px) ** 2 + (qy - py) ** 2 + (qz - pz) ** 2 < d2:
                                ok = False
                                break
                        if not ok:
                            break
                    if not ok:
                        break
                if not ok:
                    break
            if ok:
                p = (px, py, pz)
                pos.append(p)
                grid.setdefault((ci, cj, ck), []).append(p)
                if len(pos) == n:
                    break
    return np.array(pos)


def write(prefix, pos, radius, density, half, zlo, zhi):
    with open(prefix + ".csv", "w") as f:
        f.write("x,y,z\n")
        for p in pos:
            f.write(f"{p[0]:.17g},{p[1]:.17g},{p[2]:.17g}\n")
    lo = (-half, -half, zlo)     # the simulation domain of the LIGGGHTS / LAMMPS decks
    hi = (half, half, zhi)
    with open(prefix + ".data", "w") as f:
        f.write(f"# {len(pos)} beads R = {radius} m, rho = {density} kg/m3 (bench/gen_packing.py)\n\n")
        f.write(f"{len(pos)} atoms\n2 atom types\n\n")
        f.write(f"{lo[0]:.17g} {hi[0]:.17g} xlo xhi\n{lo[1]:.17g} {hi[1]:.17g} ylo yhi\n"
                f"{lo[2]:.17g} {hi[2]:.17g} zlo zhi\n\nAtoms\n\n")
        for i, p in enumerate(pos):
            f.write(f"{i + 1} 1 {2 * radius:.17g} {density:.17g} {p[0]:.17g} {p[1]:.17g} {p[2]:.17g}\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("prefix")
    ap.add_argument("-n", type=int, default=1500)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--scale", type=float, default=1.0, help="multiply every side of the box by this")
    ap.add_argument("--radius", type=float, default=0.003)
    ap.add_argument("--density", type=float, default=1768.0)
    ap.add_argument("--domain", type=float, nargs=3, metavar=("HALF", "ZLO", "ZHI"),
                    default=None, help="domain of the data file: x, y in [-HALF, HALF], z in [ZLO, ZHI] "
                    "(default: 1.1, -0.3, 0.2 m times --scale, which holds the vane's sweep)")
    a = ap.parse_args()
    R = a.radius
    hi = np.array([33 * R, 23 * R, 26 * R]) * a.scale
    pos = place(a.n, [0.0, 0.0, 0.0], hi, R, a.seed)
    dom = a.domain or [1.1 * a.scale, -0.3 * a.scale, 0.2 * a.scale]
    write(a.prefix, pos, R, a.density, *dom)
    frac = a.n * 4 / 3 * math.pi * R ** 3 / np.prod(hi)
    print(f"{a.prefix}: {a.n} beads, box {hi / R} R, packing fraction {frac:.3f}", file=sys.stderr)


if __name__ == "__main__":
    main()
