"""Draws one figure, and says so in one line when its runs lack a series it needs (runs of another
code, e.g. LAMMPS: docs/lammps.md), instead of a traceback.

    draw.py FIGURE [--note FILE]

Runs figures/FIGURE.py's main(). With --note, FILE records the outcome ("drawn" or "not drawn:
...") and the exit status is 0 either way (make's target for a figure that cannot be drawn);
without it a missing series exits with status 3.
"""
from __future__ import annotations

import argparse
import importlib
import sys
from pathlib import Path

import vanedem_data as vd


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("figure")
    ap.add_argument("--note", type=Path)
    a = ap.parse_args(argv)
    module = importlib.import_module(a.figure)
    try:
        module.main()
        outcome, status = f"drawn: {a.figure}.png", 0
    except vd.MissingSeries as error:
        outcome, status = f"not drawn: {error}", 3
        print(f"{a.figure}: {outcome}", file=sys.stderr)
    if a.note:
        a.note.parent.mkdir(parents=True, exist_ok=True)
        a.note.write_text(outcome + "\n")
        return 0
    return status


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    sys.exit(main())
