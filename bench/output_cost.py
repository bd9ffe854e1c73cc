#!/usr/bin/python3
"""The cost of writing the output as it goes, with checkpoints (issue 16), against an engine that
writes everything at the end: the same runs made by two binaries in alternation, A B A B ...

    bench/output_cost.py --old OLD/vanedem --new build/bin/vanedem [--pairs 5] [--case bench]
    bench/output_cost.py ... --case big [--pairs 3]

  --case bench  the bench run (bench/bench.toml, 1500 beads, --duration of simulated time, no
                snapshots), at the default output intervals
  --case big    150 000 beads (the scaling mode's box of bench/run_bench.py), --big-duration of
                simulated time, a snapshot every --big-snapshot s

For each run it reads the whole process's wall time and processor time (user + sys, from
os.wait4) and its peak resident memory (ru_maxrss), and the file's `wall_time` attribute; it
prints the medians of each binary, their ratio, the median of the pairwise ratios (each pair run
one after the other, so that a change in the machine's speed falls on both), and the spread
(smallest and largest pairwise ratio). Extra --set options go to both binaries (e.g.
--set output.checkpoint_interval=1 to measure checkpoints): the old binary rejects the new keys,
so they are given to the new one only.
"""
import argparse
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
R = 0.003  # m
ZMIN, ZMAX = -80 * R, 50 * R  # m, the vane's edges (SPEC section 1)


def case_sets(args):
    if args.case == "bench":
        return [f"run.duration={args.duration}"]
    n = 150000
    s = math.sqrt(n / 1500.0)
    box = [33 * R, 23 * R * s, 26 * R * s]
    return [f"particles.count={n}", f"particles.box_max=[{box[0]!r},{box[1]!r},{box[2]!r}]",
            f"vane.z_min={ZMIN * s!r}", f"vane.z_max={ZMAX * s!r}", f"run.duration={args.big_duration}",
            f"output.snapshot_interval={args.big_snapshot}"]


def one_run(engine, sets, out):
    cmd = [engine, "run", os.path.join(HERE, "bench.toml")]
    for s in sets:
        cmd += ["--set", s]
    cmd += ["-o", out, "--quiet"]
    t0 = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.monotonic() - t0
    err = proc.stderr.read().decode()
    if status != 0:
        sys.exit(f"{' '.join(cmd)} failed: {err}")
    import h5py
    with h5py.File(out, "r") as f:
        loop = float(f.attrs["wall_time"])
    os.remove(out)
    xmf = os.path.splitext(out)[0] + ".xmf"
    if os.path.exists(xmf):
        os.remove(xmf)
    return {"wall": wall, "cpu": usage.ru_utime + usage.ru_stime, "rss_mb": usage.ru_maxrss / 1024, "loop": loop}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--old", required=True)
    ap.add_argument("--new", required=True)
    ap.add_argument("--pairs", type=int, default=5)
    ap.add_argument("--case", choices=["bench", "big"], default="bench")
    ap.add_argument("--duration", type=float, default=0.02)
    ap.add_argument("--big-duration", type=float, default=0.001)
    ap.add_argument("--big-snapshot", type=float, default=1e-4)
    ap.add_argument("--set", action="append", default=[], help="for the new binary only")
    ap.add_argument("--workdir", default=None)
    args = ap.parse_args()
    sets = case_sets(args)
    wd = args.workdir or tempfile.mkdtemp(prefix="output_cost_")
    results = {"old": [], "new": []}
    for k in range(args.pairs):
        order = ["old", "new"] if k % 2 == 0 else ["new", "old"]
        for which in order:
            engine = args.old if which == "old" else args.new
            extra = args.set if which == "new" else []
            r = one_run(engine, sets + extra, os.path.join(wd, f"{which}{k}.h5"))
            results[which].append(r)
            print(f"pair {k + 1} {which}: wall {r['wall']:.3f} s, cpu {r['cpu']:.3f} s, "
                  f"loop {r['loop']:.3f} s, peak RSS {r['rss_mb']:.0f} MB", flush=True)
    print(f"\n{args.case}: {' '.join('--set ' + s for s in sets + args.set)}")
    for key in ("wall", "cpu", "loop", "rss_mb"):
        old = [r[key] for r in results["old"]]
        new = [r[key] for r in results["new"]]
        ratios = [n / o for n, o in zip(new, old)]
        print(f"  {key:7s} median old {statistics.median(old):9.3f}  new {statistics.median(new):9.3f}  "
              f"new/old {statistics.median(new) / statistics.median(old):.4f}  "
              f"pairwise median {statistics.median(ratios):.4f} [{min(ratios):.4f}, {max(ratios):.4f}]")


if __name__ == "__main__":
    main()
