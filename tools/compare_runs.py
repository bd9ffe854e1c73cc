#!/usr/bin/python3
"""Compare two vanedem run files dataset by dataset, and their numeric root attributes.

    tools/compare_runs.py A.h5 B.h5            every dataset: bit-identical, or its largest
                                               difference relative to the dataset's scale
    tools/compare_runs.py A.h5 B.h5 --tolerance 1e-9   exit 1 if a dataset differs by more

The scale of a dataset is its largest magnitude in A, so that a difference is read against the
size of what the dataset holds, and a column that passes through zero is not judged by its
smallest values. The attributes of provenance and timing (wall_time, cpu_time, source revision,
file names, the TOML text) are not compared, nor the output's wall-clock intervals
(output.flush_interval, output.checkpoint_interval: when the file is written, not what).
"""
from __future__ import annotations

import argparse
import sys

import h5py
import numpy as np

# Root attributes that differ between two runs of the same physics.
NOT_COMPARED = {"wall_time", "cpu_time", "source_revision", "engine_version", "experiment_file",
                "experiment_toml", "overrides", "threads",
                "output.flush_interval", "output.checkpoint_interval"}


def datasets(f: h5py.File) -> dict[str, np.ndarray]:
    out = {}
    f.visititems(lambda name, obj: out.__setitem__(name, obj[()]) if isinstance(obj, h5py.Dataset) else None)
    return out


def numeric_attributes(f: h5py.File) -> dict[str, float]:
    out = {}
    for name, value in f.attrs.items():
        if name in NOT_COMPARED:
            continue
        if isinstance(value, (int, float, np.integer, np.floating, bool, np.bool_)):
            out[name] = float(value)
    return out


def relative_difference(a: np.ndarray, b: np.ndarray) -> float:
    """Largest |a - b| over the largest |a| (0 when both are all zero); NaNs must sit in the same
    places, else inf."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if a.shape != b.shape:
        return float("inf")
    nan_a, nan_b = np.isnan(a), np.isnan(b)
    if np.any(nan_a != nan_b):
        return float("inf")
    a, b = a[~nan_a], b[~nan_b]
    if a.size == 0:
        return 0.0
    scale = float(np.max(np.abs(a)))
    diff = float(np.max(np.abs(a - b)))
    if diff == 0.0:
        return 0.0
    return diff / scale if scale > 0 else float("inf")


def compare(path_a, path_b) -> dict[str, tuple[bool, float]]:
    """{name: (bit-identical, relative difference)} over the datasets of A (and B's extra
    ones, as inf) and A's numeric root attributes ('@name')."""
    out = {}
    with h5py.File(path_a, "r") as fa, h5py.File(path_b, "r") as fb:
        da, db = datasets(fa), datasets(fb)
        for name in sorted(set(da) | set(db)):
            if name not in da or name not in db:
                out[name] = (False, float("inf"))
                continue
            a, b = da[name], db[name]
            same = a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()
            out[name] = (same, 0.0 if same else relative_difference(a, b))
        aa, ab = numeric_attributes(fa), numeric_attributes(fb)
        for name in sorted(set(aa) | set(ab)):
            if name not in aa or name not in ab:
                out["@" + name] = (False, float("inf"))
                continue
            same = aa[name] == ab[name] or (np.isnan(aa[name]) and np.isnan(ab[name]))
            out["@" + name] = (same, 0.0 if same else relative_difference(np.array(aa[name]), np.array(ab[name])))
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("a")
    parser.add_argument("b")
    parser.add_argument("--tolerance", type=float, default=None,
                        help="largest relative difference allowed (default: report only)")
    args = parser.parse_args(argv)
    result = compare(args.a, args.b)
    identical = sum(same for same, _ in result.values())
    worst = 0.0
    for name, (same, rel) in result.items():
        if not same:
            print(f"  {name}: differs, {rel:.3g} of its scale")
            worst = max(worst, rel)
    print(f"{identical} of {len(result)} datasets and attributes bit-identical; "
          f"largest relative difference {worst:.3g}")
    if args.tolerance is not None and worst > args.tolerance:
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
