"""The scale run of issue 15 (`bench/run_bench.py --lammps-scaling`): vanedem on 1 and 2 threads
against LAMMPS on 1 and 2 MPI ranks, on the same run: the paper's flow scaled to N beads (the box
33 R x 23 s R x 26 s R and the vane's height scaled by s = sqrt(N / 1500), as --scaling does), a
fixed number of steps, the beads placed by vanedem (seeded) and given to LAMMPS by
`vanedem export lammps` (the same beads, the deck of docs/lammps.md: its probe samples and
checks included, as a user would run it; no snapshots).

Each repetition k uses packing k and runs the four configurations one after the other, their order
rotated from one repetition to the next. Timed is the time loop (vanedem's `wall_time`, LAMMPS'
"Loop time"); printed are the medians, the cost per bead-step, each engine's parallel efficiency
t(1) / (2 t(2)) (the median over the repetitions of the ratio within one), and the ratio of the
engines at each core count, then a Markdown table for docs/performance.md.
"""
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import time

import h5py

R = 0.003
BOX = (33 * R, 23 * R, 26 * R)
VANE_Z = (-0.24, 0.15)


def overrides(n, steps, dt):
    s = math.sqrt(n / 1500.0)
    box = (BOX[0], BOX[1] * s, BOX[2] * s)
    return [f"particles.count={n}", f"particles.box_max=[{box[0]!r},{box[1]!r},{box[2]!r}]",
            f"vane.z_min={VANE_Z[0] * s!r}", f"vane.z_max={VANE_Z[1] * s!r}",
            f"run.duration={steps * dt!r}", "output.snapshot_interval=0"]


def mpirun(ranks):
    root = ["--allow-run-as-root"] if os.geteuid() == 0 else []
    return ["mpirun", *root, "-np", str(ranks), "lmp"]


def env1():
    e = dict(os.environ)
    e["OMP_NUM_THREADS"] = "1"
    return e


def run(cmd, log, cwd=None):
    t0 = time.perf_counter()
    with open(log, "w") as f:
        p = subprocess.run(cmd, cwd=cwd, stdout=f, stderr=subprocess.STDOUT, env=env1())
    if p.returncode != 0:
        sys.exit(f"lammps_scaling: {' '.join(cmd)} failed (status {p.returncode}), see {log}")
    return time.perf_counter() - t0


def loop_time(log):
    m = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps", open(log, errors="replace").read())
    if not m:
        sys.exit(f"lammps_scaling: no 'Loop time' in {log}")
    best = max(m, key=lambda x: int(x[2]))
    return float(best[0]), int(best[2])


def main(args):
    if shutil.which("lmp") is None or shutil.which("mpirun") is None:
        sys.exit("run_bench: lmp or mpirun not found (apt-get install -y lammps)")
    here = os.path.dirname(os.path.abspath(__file__))
    experiment = os.path.join(os.path.dirname(here), "experiments", "paper.toml")
    counts = [int(c) for c in args.lammps_counts.split(",")]
    wd = args.workdir
    os.makedirs(wd, exist_ok=True)
    # dt: vanedem's own (the paper's tc/50), read from a one-step run
    probe = os.path.join(wd, "dt.h5")
    subprocess.run([args.vanedem, "run", experiment, "--set", "particles.count=1", "--set", "run.duration=1e-6",
                    "--set", "output.snapshot_interval=0", "-o", probe, "--quiet"], check=True)
    with h5py.File(probe) as f:
        dt = float(f.attrs["run.dt_resolved"])
    configs = [("vanedem", 1), ("vanedem", 2), ("lammps", 1), ("lammps", 2)]
    times = {(n, c): [] for n in counts for c in configs}
    revision = ""
    for k in range(1, args.reps + 1):
        for n in counts:
            sets = overrides(n, args.lammps_steps, dt) + [f"particles.seed={k}"]
            set_args = [a for s in sets for a in ("--set", s)]
            deck = os.path.join(wd, f"lammps_{n}_{k}")
            subprocess.run([args.vanedem, "export", "lammps", experiment, *set_args, "-o", deck], check=True)
            order = configs[(k - 1) % 4:] + configs[:(k - 1) % 4]
            for code, cores in order:
                tag = f"{code}_{n}_{k}_{cores}"
                if code == "vanedem":
                    out = os.path.join(wd, tag + ".h5")
                    run([args.vanedem, "run", experiment, *set_args, "-o", out, "--quiet", "--threads", str(cores)],
                        os.path.join(wd, tag + ".log"))
                    with h5py.File(out) as f:
                        t, steps = float(f.attrs["wall_time"]), int(f.attrs["steps"])
                        revision = f"{f.attrs['engine_version']} ({f.attrs['source_revision']})"
                    os.remove(out)
                else:
                    log = os.path.join(deck, f"log_{cores}.lammps")
                    run(mpirun(cores) + ["-in", "in.vanedem", "-log", log, "-screen", "none"],
                        os.path.join(wd, tag + ".out"), cwd=deck)
                    t, steps = loop_time(log)
                if steps != args.lammps_steps:
                    sys.exit(f"lammps_scaling: {tag} ran {steps} steps, not {args.lammps_steps}")
                times[n, (code, cores)].append(t)
                print(f"N {n:8d} rep {k} {code:8s} {cores} core(s): loop {t:8.2f} s, "
                      f"{n * steps / t:.3e} bead-steps/s", flush=True)
            for name in os.listdir(deck):   # the dumps and logs of a large run are big
                if name.endswith(".dump") or name == "beads.data":
                    os.remove(os.path.join(deck, name))
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"\nvanedem {revision}; LAMMPS: {subprocess.run(['lmp', '-h'], capture_output=True, text=True).stdout.splitlines()[1].strip()}")
    print(f"load average at the end: {load} (on {os.cpu_count()} cores); {args.lammps_steps} steps of dt = {dt:.6g} s")
    rows = []
    for n in counts:
        med = {c: statistics.median(times[n, c]) for c in configs}

        def paired(a, b):   # median over the repetitions of t_a / t_b (same packing, side by side)
            return statistics.median(x / y for x, y in zip(times[n, a], times[n, b]))
        for code in ("vanedem", "lammps"):
            for cores in (1, 2):
                c = (code, cores)
                eff = paired((code, 1), (code, 2)) / 2 if cores == 2 else 1.0
                ratio = paired(("lammps", cores), ("vanedem", cores))
                rows.append((n, code, cores, med[c], min(times[n, c]), max(times[n, c]),
                             med[c] / (n * args.lammps_steps), eff, ratio))
    print(f"{'beads':>8s} {'code':8s} {'cores':>5s} {'median s':>9s} {'min':>8s} {'max':>8s} {'ns/bead-step':>13s} "
          f"{'efficiency':>10s} {'LAMMPS/vanedem':>15s}")
    for n, code, cores, med, lo, hi, cost, eff, ratio in rows:
        print(f"{n:8d} {code:8s} {cores:5d} {med:9.2f} {lo:8.2f} {hi:8.2f} {cost * 1e9:13.1f} {eff:10.2f} {ratio:15.2f}")
    print("\n<!-- markdown table -->")
    print("| beads | code | cores | median loop time (s) | min–max (s) | ns per bead-step | parallel efficiency "
          "t(1)/(2 t(2)) | LAMMPS / vanedem, same cores |")
    print("|---|---|---|---|---|---|---|---|")
    for n, code, cores, med, lo, hi, cost, eff, ratio in rows:
        print(f"| {n} | {code} | {cores} | {med:.2f} | {lo:.2f}–{hi:.2f} | {cost * 1e9:.1f} | "
              f"{eff:.2f} | {ratio:.2f} |")
    print(f"(medians over {args.reps} repetitions; the efficiency and the ratio are medians of the ratios "
          f"of runs made side by side, in the same repetition)")
    return 0
