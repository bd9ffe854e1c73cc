#!/usr/bin/python3
"""Speed bench (issue 4): vanedem against LIGGGHTS and LAMMPS on the same run.

  bench/run_bench.py [--reps 5] [--duration 0.05] [--codes vanedem,liggghts,lammps]
  bench/run_bench.py --scaling [--reps 3] [--scaling-duration 0.02] [--counts 1500,15000,150000]
                     [--threads 1,2]
  bench/run_bench.py --tune [--duration 0.05]      (the settings of LIGGGHTS and LAMMPS)
  bench/run_bench.py --lammps-scaling [--reps 3] [--lammps-counts 150000] [--lammps-steps 2000]
                     (vanedem on 1 and 2 threads against LAMMPS on 1 and 2 MPI ranks, through
                     `vanedem export lammps`: bench/lammps_scaling.py)

Comparison mode: for repetition k = 1..reps, one packing of 1500 beads (bench/gen_packing.py,
seed k) is run by each code in turn, the order rotating from one repetition to the next, on one
thread each (OMP_NUM_THREADS=1, one MPI rank, no mpirun): the paper's flow at 500 rpm, mu = 0.3
(bead/vane), mu' = 0.2 (bead/bead), Kn, Kt, bn, dt as SPEC section 3, for --duration of simulated
time. It prints, per code, the median wall time of the time loop (vanedem: the `wall_time`
attribute; LIGGGHTS and LAMMPS: their "Loop time"), the ratio to vanedem, bead-steps per second,
and the mean effective friction in the probe with its statistical noise, and says whether the
codes agree.

Noise of mu_eff: each run's mean is Sum T / Sum N over the run; its standard error is estimated
(a) within the run by batch means over --blocks contiguous time blocks (ratio estimator), and
(b) over the repetitions, whose packings differ, as the standard deviation of the run means over
sqrt(reps). Two codes agree when the mean of their paired (same packing) differences is within
2 standard errors of zero, the standard error taken as the larger of (b) for the differences and
(a) combined over the runs. LIGGGHTS and LAMMPS cap |T| at mu |N| even when N < 0, where SPEC
(and vanedem) set T = 0: their compared mean counts |T| of the contacts with N > 0 only; their
plain Sum|T| / Sum N is printed as "raw" (docs/performance.md, "Where the other codes differ").

Scaling mode: vanedem only, at 1500, 15 000 and 150 000 beads: the same flow in a box scaled by
s = (N/1500)^(1/2) across the vane (y) and in height (z), x in [0, 33 R] as in the paper, the vane's
z range scaled by s too, beads placed by vanedem itself (seeded); prints the cost per bead-step
relative to 1500, and with --threads 1,2 the speed-up of vanedem's threads (`vanedem run
--threads N`) over one thread, on the same packings. Each repetition runs every size and thread
count once, and both ratios are medians over the repetitions of ratios within one.

Everything is written under --workdir (default /tmp/vanedem-bench); the last lines printed are a
Markdown table for docs/performance.md.
"""
import argparse
import math
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys
import time

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
PY = "/usr/bin/python3"

# ---------------------------------------------------------------------------------------------
# The run's parameters (SPEC sections 1-3, bench/bench.toml); checked against what vanedem
# resolves from bench.toml, so that the three codes cannot drift apart silently.
R = 0.003
RHO = 1768.0
KN = 75000.0
NU = 0.3
E_REST = 0.2
MU_WALL = 0.3
MU_BEAD = 0.2
RPM = 500.0
LP, ZMIN, ZMAX = 0.99, -0.24, 0.15
PROBE = (0.15 - 0.03, 0.15 + 0.03, 0.009, 0.069)   # x_lo, x_hi, z_lo, z_hi (vane frame)

MASS = 4.0 / 3.0 * math.pi * R ** 3 * RHO
KT = 2.0 * (1.0 - NU) / (2.0 - NU) * KN
ZETA = abs(math.log(E_REST)) / math.sqrt(math.pi ** 2 + math.log(E_REST) ** 2)
BN_PAIR = 2.0 * math.sqrt(MASS / 2.0 * KN) * ZETA      # m* = m/2
BN_WALL = 2.0 * math.sqrt(MASS * KN) * ZETA            # m* = m
TC = math.pi / (math.sqrt(KN / (MASS / 2.0)) * math.sqrt(1.0 - ZETA ** 2))
DT = TC / 50.0
PERIOD = 60.0 / RPM

# Settings of the other codes (the fastest found here, see docs/performance.md)
LIGGGHTS_SKIN = 0.009
LIGGGHTS_BOUNDARY = "m"
LIGGGHTS_MESH = (11, 4)          # vane STL: 11 x 4 rectangles of 2 triangles each
LAMMPS_SKIN = 0.006
LAMMPS_BOUNDARY = "m"
PROBE_EVERY = 100                # LIGGGHTS/LAMMPS sample the probe every this many steps (every 10
                                 # costs LAMMPS 40 % and LIGGGHTS 25 % more time; 100 costs <= 3 %)


def env1():
    e = dict(os.environ)
    e["OMP_NUM_THREADS"] = "1"
    return e


def run_cmd(cmd, log, cwd, cpu):
    """Runs cmd; returns (wall-clock s, CPU s = user + sys) of the whole process."""
    if cpu is not None:
        cmd = ["taskset", "-c", str(cpu)] + cmd
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    with open(log, "w") as f:
        p = subprocess.run(cmd, cwd=cwd, stdout=f, stderr=subprocess.STDOUT, env=env1())
    t = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode != 0:
        sys.exit(f"run_bench: {' '.join(cmd)} failed (status {p.returncode}), see {log}")
    return t, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


def nsteps_for(duration):
    """vanedem's count of steps for a duration (the nearest whole number of dt)."""
    return int(round(duration / DT))


# ---------------------------------------------------------------------------------------------
# mu_eff statistics

def ratio_and_se(T, N, blocks):
    """Sum T / Sum N over a series of per-sample sums, and its batch-means standard error."""
    T = np.asarray(T, float)
    N = np.asarray(N, float)
    if N.sum() <= 0:
        return float("nan"), float("nan")
    mu = T.sum() / N.sum()
    nz = np.nonzero(N)[0]
    if len(nz) < 2 * blocks:
        return mu, float("nan")
    # blocks over the stretch of the run where the probe has contacts
    idx = np.array_split(np.arange(nz[0], nz[-1] + 1), blocks)
    Tb = np.array([T[i].sum() for i in idx])
    Nb = np.array([N[i].sum() for i in idx])
    resid = Tb - mu * Nb
    se = math.sqrt((resid ** 2).sum() / (blocks * (blocks - 1))) / Nb.mean()
    return mu, se


def read_probe_file(path):
    """fix ave/time output: step, Sum|T|, Sum N, count, Sum|T| over the contacts with N > 0."""
    a = np.loadtxt(path, comments="#", ndmin=2)
    return a[:, 1], a[:, 2], a[:, 4]


def loop_time(log):
    txt = open(log, errors="replace").read()
    m = re.findall(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps", txt)
    if not m:
        sys.exit(f"run_bench: no 'Loop time' in {log}")
    end = re.findall(r"BENCH_END xmean ([0-9.eE+-]+) atoms (\d+)", txt)
    xm = float(end[-1][0]) if end else float("nan")
    return float(m[-1][0]), int(m[-1][1]), xm


# ---------------------------------------------------------------------------------------------
# the three codes

class Runner:
    def __init__(self, args):
        self.a = args
        self.wd = args.workdir
        os.makedirs(self.wd, exist_ok=True)
        self.vanedem = args.vanedem
        self.lig = dict(skin=LIGGGHTS_SKIN, bnd=LIGGGHTS_BOUNDARY, mesh=LIGGGHTS_MESH)
        self.lmp = dict(skin=LAMMPS_SKIN, bnd=LAMMPS_BOUNDARY)
        self.checked = False

    def mesh(self, nx, nz):
        path = os.path.join(self.wd, f"vane_{nx}x{nz}.stl")
        if not os.path.exists(path):
            subprocess.run([PY, os.path.join(HERE, "vane_stl.py"), path, "--length", str(LP),
                            "--zmin", str(ZMIN), "--zmax", str(ZMAX), "--nx", str(nx),
                            "--nz", str(nz)], check=True)
        return path

    def packing(self, seed):
        prefix = os.path.join(self.wd, f"packing{seed}")
        if not os.path.exists(prefix + ".data"):
            # the data file's box: the beads' bounding box plus a margin; with boundary m both
            # codes grow the domain from it as the beads spread
            subprocess.run([PY, os.path.join(HERE, "gen_packing.py"), prefix, "-n", "1500",
                            "--seed", str(seed), "--domain", "0.11", "-0.001", "0.08"],
                           check=True, stderr=subprocess.DEVNULL)
        return prefix

    def vanedem_run(self, prefix, tag, duration):
        out = os.path.join(self.wd, f"{tag}.h5")
        cmd = [self.vanedem, "run", os.path.join(HERE, "bench.toml"),
               "--set", f'particles.file="{prefix}.csv"', "--set", f"run.duration={duration}",
               "--set", f"contact.clamp_normal={'true' if self.a.clamp else 'false'}",
               "-o", out, "--quiet"]
        wall, cpu = run_cmd(cmd, os.path.join(self.wd, f"{tag}.log"), self.wd, self.a.cpu)
        with h5py.File(out, "r") as f:
            at = f.attrs
            if not self.checked:
                self.check_params(at)
            s = f["series"]
            T, N = s["probe_sum_T"][1:], s["probe_sum_N"][1:]
            mu, se = ratio_and_se(T, N, self.a.blocks)
            # SPEC: T = 0 when N <= 0, so the raw and the N > 0 sums are the same here
            res = dict(loop=float(at["wall_time"]), process=wall, cpu=cpu, steps=int(at["steps"]),
                       beads=int(at["bead_count"]), mu=float(at["mu_eff_mean"]), mu_blocks=mu,
                       mu_raw=float(at["mu_eff_mean"]), se=se, xmean=float(s["x_mean"][-1]))
        if not self.a.keep:
            os.remove(out)
        return res

    def check_params(self, at):
        want = {"contact.kt_resolved": KT, "contact.bn_pair": BN_PAIR, "contact.bn_wall": BN_WALL,
                "run.dt_resolved": DT, "particles.mass": MASS, "contact.mu_wall": MU_WALL,
                "contact.mu_bead": MU_BEAD, "vane.rpm": RPM, "contact.kn": KN}
        for k, v in want.items():
            got = float(at[k])
            if abs(got - v) > 1e-9 * abs(v):
                sys.exit(f"run_bench: vanedem resolved {k} = {got}, the decks use {v}")
        self.checked = True
        self.revision = f"{at['engine_version']} ({at['source_revision']})"

    def common_vars(self, duration, probefile):
        return {"kn": KN, "kt": KT, "mup": MU_BEAD, "muw": MU_WALL, "period": PERIOD, "dt": DT,
                "nsteps": nsteps_for(duration), "pxlo": PROBE[0], "pxhi": PROBE[1],
                "pzlo": PROBE[2], "pzhi": PROBE[3], "every": PROBE_EVERY, "probefile": probefile}

    def external(self, exe, deck, prefix, tag, duration, extra):
        probefile = f"{tag}.probe"
        v = self.common_vars(duration, probefile)
        v.update(extra)
        v["data"] = prefix + ".data"
        cmd = [exe, "-in", os.path.join(HERE, deck), "-echo", "none",
               "-log", f"{tag}.log"]
        for k, val in v.items():
            cmd += ["-var", k, repr(val) if isinstance(val, float) else str(val)]
        log = os.path.join(self.wd, f"{tag}.log")
        wall, cpu = run_cmd(cmd, os.path.join(self.wd, f"{tag}.out"), self.wd, self.a.cpu)
        loop, steps, xm = loop_time(log)
        T, N, Tpos = read_probe_file(os.path.join(self.wd, probefile))
        # the comparable mean counts |T| of the contacts with N > 0 only (SPEC: T = 0 if N <= 0);
        # mu_raw is this code's own Sum|T| / Sum N
        mu, se = ratio_and_se(Tpos, N, self.a.blocks)
        mu_raw, _ = ratio_and_se(T, N, self.a.blocks)
        return dict(loop=loop, process=wall, cpu=cpu, steps=steps, beads=1500, mu=mu,
                    mu_blocks=mu, mu_raw=mu_raw, se=se, xmean=xm)

    def liggghts_run(self, prefix, tag, duration):
        return self.external("liggghts", "in.vane.liggghts", prefix, tag, duration,
                             {"mesh": self.mesh(*self.lig["mesh"]), "bnp": BN_PAIR,
                              "bnw": BN_WALL, "skin": self.lig["skin"], "bnd": self.lig["bnd"],
                              "lim": "on" if self.a.clamp else "off"})

    def lammps_run(self, prefix, tag, duration):
        return self.external("lmp", "in.vane.lammps", prefix, tag, duration,
                             {"gnp": BN_PAIR / (MASS / 2.0), "gnw": BN_WALL / MASS, "Lp": LP,
                              "zmin": ZMIN, "zmax": ZMAX, "thick": 10 * R,
                              "skin": self.lmp["skin"], "bnd": self.lmp["bnd"]})


# ---------------------------------------------------------------------------------------------

def fmt_mu(mu, se):
    return f"{mu:.4f} ± {se:.4f}" if math.isfinite(se) else f"{mu:.4f}"


def comparison(args):
    r = Runner(args)
    codes = args.codes.split(",")
    fns = {"vanedem": r.vanedem_run, "liggghts": r.liggghts_run, "lammps": r.lammps_run}
    for c in codes:
        if c not in fns:
            sys.exit(f"run_bench: unknown code {c}")
    res = {c: [] for c in codes}
    print(f"# parameters: m = {MASS:.6e} kg, Kn = {KN} N/m, Kt = {KT:.6f} N/m, "
          f"bn(bead-bead) = {BN_PAIR:.6f} N s/m, bn(bead-vane) = {BN_WALL:.6f} N s/m, "
          f"tc = {TC:.6e} s, dt = {DT:.6e} s, {nsteps_for(args.duration)} steps, "
          f"mu = {MU_WALL}, mu' = {MU_BEAD}, {RPM} rpm, normal force "
          f"{'clamped at 0 (LAMMPS: not available, unclamped)' if args.clamp else 'not clamped'}",
          flush=True)
    print(f"# load average at the start: {' '.join(f'{x:.2f}' for x in os.getloadavg())} "
          f"(on {os.cpu_count()} cores)", flush=True)
    for k in range(1, args.reps + 1):
        prefix = r.packing(k)
        order = codes[(k - 1) % len(codes):] + codes[:(k - 1) % len(codes)]
        for c in order:
            x = fns[c](prefix, f"{c}_{k}", args.duration)
            res[c].append(x)
            print(f"rep {k} {c:9s} loop {x['loop']:8.3f} s  process {x['process']:8.3f} s "
                  f"(cpu {x['cpu']:8.3f} s)  steps {x['steps']}  mu_eff {fmt_mu(x['mu'], x['se'])}"
                  f" (raw {x['mu_raw']:.4f})  x_mean(end) {x['xmean'] / R:7.2f} R", flush=True)

    print()
    if "vanedem" in codes:
        print(f"vanedem {r.revision}")
    print(f"load average at the end: {' '.join(f'{x:.2f}' for x in os.getloadavg())} "
          f"(on {os.cpu_count()} cores)")
    base = statistics.median(x["loop"] for x in res[codes[0]])
    base_cpu = statistics.median(x["cpu"] for x in res[codes[0]])
    rows = []
    stats = {}
    for c in codes:
        loops = [x["loop"] for x in res[c]]
        med = statistics.median(loops)
        cpu = statistics.median(x["cpu"] for x in res[c])
        steps = res[c][0]["steps"]
        mus = np.array([x["mu"] for x in res[c]])
        raw = np.array([x["mu_raw"] for x in res[c]])
        ses = np.array([x["se"] for x in res[c]])
        se_rep = mus.std(ddof=1) / math.sqrt(len(mus)) if len(mus) > 1 else float("nan")
        se_blk = math.sqrt(np.nansum(ses ** 2)) / len(ses)
        stats[c] = (mus, ses)
        rows.append(dict(code=c, med=med, lo=min(loops), hi=max(loops), ratio=med / base,
                         bps=1500 * steps / med, cpu=cpu, cpu_ratio=cpu / base_cpu,
                         mean=mus.mean(), raw=raw.mean(),
                         se_rep=se_rep, se_blk=se_blk,
                         xm=np.mean([x["xmean"] for x in res[c]]) / R))
    print(f"{'code':9s} {'median s':>9s} {'min':>8s} {'max':>8s} {'/' + codes[0]:>9s} "
          f"{'bead-steps/s':>13s} {'cpu s':>8s} {'cpu/':>5s}  mu_eff  ±SE(reps) ±SE(blocks)   raw  "
          f"x_mean(end)")
    for w in rows:
        print(f"{w['code']:9s} {w['med']:9.3f} {w['lo']:8.3f} {w['hi']:8.3f} {w['ratio']:9.2f} "
              f"{w['bps']:13.3e} {w['cpu']:8.3f} {w['cpu_ratio']:5.2f}  {w['mean']:.4f}  "
              f"{w['se_rep']:.4f}    "
              f"{w['se_blk']:.4f}    {w['raw']:.4f}  {w['xm']:7.2f} R")
    print()
    for c in codes[1:]:
        d = stats[c][0] - stats[codes[0]][0]
        se_d = d.std(ddof=1) / math.sqrt(len(d)) if len(d) > 1 else 0.0
        se_b = math.sqrt(np.nansum(stats[c][1] ** 2) + np.nansum(stats[codes[0]][1] ** 2)) / len(d)
        se = max(se_d, se_b)
        ok = abs(d.mean()) <= 2 * se
        print(f"mu_eff {c} - {codes[0]}: {d.mean():+.4f} ± {se:.4f} (paired over {len(d)} "
              f"packings) -> {'agree' if ok else 'DO NOT agree'} within 2 SE")
    others = [w for w in rows if w["code"] != codes[0]]
    if others:
        best = min(others, key=lambda w: w["med"])
        print(f"{codes[0]} is {best['med'] / base:.2f}x as fast as the faster other code "
              f"({best['code']}) in loop time, {best['cpu_ratio']:.2f}x in process CPU time")

    print("\n<!-- markdown table -->")
    print(f"| code | median loop time (s) | min–max (s) | time / {codes[0]} | bead-steps/s | "
          f"median process CPU (s) | CPU / {codes[0]} | μeff (mean of {args.reps}) | ±SE packings | "
          f"±SE blocks | μeff raw |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for w in rows:
        print(f"| {w['code']} | {w['med']:.2f} | {w['lo']:.2f}–{w['hi']:.2f} | {w['ratio']:.2f} | "
              f"{w['bps']:.3g} | {w['cpu']:.2f} | {w['cpu_ratio']:.2f} | {w['mean']:.4f} | "
              f"{w['se_rep']:.4f} | "
              f"{w['se_blk']:.4f} | {w['raw']:.4f} |")
    return 0


def tune(args):
    """Loop time of LIGGGHTS and LAMMPS over their free settings, on packing 1."""
    r = Runner(args)
    prefix = r.packing(1)
    rows = []
    for mesh in ((1, 1), (11, 4)):
        for skin in (0.003, 0.0045, 0.006, 0.009, 0.012):
            r.lig.update(skin=skin, mesh=mesh)
            x = r.liggghts_run(prefix, f"tune_liggghts_{mesh[0]}x{mesh[1]}_{skin}", args.duration)
            rows.append(("liggghts", f"mesh {mesh[0]}x{mesh[1]} x 2 triangles, skin {skin}", x))
            print(rows[-1][0], rows[-1][1], f"loop {x['loop']:.3f} s cpu {x['cpu']:.3f} s", flush=True)
    for skin in (0.003, 0.0045, 0.006, 0.009):
        r.lmp.update(skin=skin)
        x = r.lammps_run(prefix, f"tune_lammps_{skin}", args.duration)
        rows.append(("lammps", f"skin {skin}", x))
        print(rows[-1][0], rows[-1][1], f"loop {x['loop']:.3f} s cpu {x['cpu']:.3f} s", flush=True)
    print("\n<!-- markdown table -->")
    print("| code | setting | loop time (s) | process CPU (s) |")
    print("|---|---|---|---|")
    for c, what, x in rows:
        print(f"| {c} | {what} | {x['loop']:.2f} | {x['cpu']:.2f} |")
    return 0


def scaling(args):
    counts = [int(c) for c in args.counts.split(",")]
    thread_counts = [int(t) for t in args.threads.split(",")]
    wd = args.workdir
    os.makedirs(wd, exist_ok=True)
    base_box = np.array([33 * R, 23 * R, 26 * R])
    rows = []
    sets = {}
    for n in counts:
        # x stays [0, 33 R]: a box longer along the vane would put beads at rest where the vane
        # already moves at several times the paper's 5 m/s (the first contacts would blow up);
        # the layer is made thicker (y) and taller (z), and the vane taller with it
        s = math.sqrt(n / 1500.0)
        box = base_box * np.array([1.0, s, s])
        sets[n] = (s, [f"particles.count={n}", f"particles.box_max=[{box[0]!r},{box[1]!r},{box[2]!r}]",
                       f"vane.z_min={ZMIN * s!r}", f"vane.z_max={ZMAX * s!r}",
                       f"run.duration={args.scaling_duration}"])
    times = {(n, t): [] for n in counts for t in thread_counts}
    contacts = {n: [] for n in counts}
    steps = {}
    for k in range(1, args.reps + 1):
        # within each repetition every size and thread count runs once, one after the other (the
        # thread counts on the same packing), so that a change in the machine's speed falls on
        # all of them and the ratios below are of runs made side by side
        for n in counts:
            for t in thread_counts:
                out = os.path.join(wd, f"scaling_{n}_{k}_{t}.h5")
                cmd = [args.vanedem, "run", os.path.join(HERE, "bench.toml")]
                for x in sets[n][1] + [f"particles.seed={k}"]:
                    cmd += ["--set", x]
                cmd += ["-o", out, "--quiet", "--threads", str(t)]
                # (--threads sets the team itself; OMP_NUM_THREADS=1 from env1() does not limit it)
                run_cmd(cmd, os.path.join(wd, f"scaling_{n}_{k}_{t}.log"), wd,
                        args.cpu if t == 1 else None)
                with h5py.File(out, "r") as f:
                    times[n, t].append(float(f.attrs["wall_time"]))
                    steps[n] = int(f.attrs["steps"])
                    nb = int(f.attrs["bead_count"])
                    revision = f"{f.attrs['engine_version']} ({f.attrs['source_revision']})"
                    # bead-bead contacts per bead and step (pp_contacts: sums over the steps)
                    if t == thread_counts[0]:
                        contacts[n].append(float(f["series/pp_contacts"][:].sum()) / (nb * steps[n]))
                if not args.keep:
                    os.remove(out)
                print(f"N {n:7d} rep {k} threads {t}: loop {times[n, t][-1]:8.3f} s, {steps[n]} steps, "
                      f"{nb * steps[n] / times[n, t][-1]:.3e} bead-steps/s", flush=True)
    n0 = counts[0]
    for n in counts:
        for t in thread_counts:
            med = statistics.median(times[n, t])
            # speed-up: the median over the repetitions of the paired ratio (same packing, run
            # one after the other), steadier than a ratio of medians when the machine drifts
            up = statistics.median(a / b for a, b in zip(times[n, thread_counts[0]], times[n, t]))
            # cost per bead-step relative to the first size, likewise paired by repetition
            rel = statistics.median((a / (n * steps[n])) / (b / (n0 * steps[n0]))
                                    for a, b in zip(times[n, t], times[n0, t]))
            rows.append((n, sets[n][0], steps[n], t, med, med / (n * steps[n]), float(np.mean(contacts[n])), up, rel))
    print()
    print(f"vanedem {revision}")
    print(f"load average at the end: {' '.join(f'{x:.2f}' for x in os.getloadavg())} "
          f"(on {os.cpu_count()} cores)")
    print(f"{'beads':>7s} {'scale':>6s} {'steps':>6s} {'threads':>7s} {'median s':>9s} {'ns/bead-step':>13s} "
          f"{'bead-steps/s':>13s} {'cost / ' + str(counts[0]):>12s} {'speed-up':>9s} {'contacts/bead':>14s}")
    for n, s, nsteps, t, med, c, z, up, rel in rows:
        print(f"{n:7d} {s:6.3f} {nsteps:6d} {t:7d} {med:9.3f} {c * 1e9:13.2f} {1 / c:13.3e} "
              f"{rel:12.2f} {up:9.2f} {z:14.3f}")
    print("\n<!-- markdown table -->")
    print(f"| beads | y, z scale | steps | threads | median loop time (s) | ns per bead-step | "
          f"bead-steps/s | cost / {counts[0]} (same threads) | speed-up over {thread_counts[0]} thread | "
          f"bead-bead contacts per bead |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for n, s, nsteps, t, med, c, z, up, rel in rows:
        print(f"| {n} | {s:.3f} | {nsteps} | {t} | {med:.2f} | {c * 1e9:.1f} | {1 / c:.3g} | "
              f"{rel:.2f} | {up:.2f} | {z:.2f} |")
    print(f"(cost / {n0} and speed-up: medians over the {args.reps} repetitions of the ratios of runs "
          f"made side by side, the same repetition's; a repetition runs every size and thread count "
          f"once)")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--reps", type=int, default=None,
                    help="repetitions (packings) per code: 5, or 3 in the scaling mode")
    ap.add_argument("--duration", type=float, default=0.05, help="simulated time (s)")
    ap.add_argument("--codes", default="vanedem,liggghts,lammps",
                    help="comma-separated; the first is the reference of the ratios")
    ap.add_argument("--blocks", type=int, default=10, help="time blocks for the within-run noise")
    ap.add_argument("--scaling", action="store_true", help="the scaling mode (vanedem only)")
    ap.add_argument("--scaling-duration", type=float, default=0.02)
    ap.add_argument("--threads", default="1",
                    help="scaling mode: thread counts of vanedem to run, e.g. 1,2 (OpenMP builds)")
    ap.add_argument("--tune", action="store_true",
                    help="time LIGGGHTS and LAMMPS over their neighbour skin (and LIGGGHTS' mesh)")
    ap.add_argument("--counts", default="1500,15000,150000")
    ap.add_argument("--lammps-scaling", action="store_true",
                    help="vanedem 1 and 2 threads against LAMMPS 1 and 2 MPI ranks (bench/lammps_scaling.py)")
    ap.add_argument("--lammps-counts", default="150000", help="--lammps-scaling: bead counts")
    ap.add_argument("--lammps-steps", type=int, default=2000, help="--lammps-scaling: steps of each run")
    ap.add_argument("--vanedem", default=os.path.join(REPO, "build", "bin", "vanedem"))
    ap.add_argument("--workdir", default="/tmp/vanedem-bench")
    ap.add_argument("--cpu", type=int, default=None, help="pin every run to this core (taskset)")
    ap.add_argument("--keep", action="store_true", help="keep vanedem's HDF5 files")
    ap.add_argument("--clamp", action="store_true",
                    help="clamp the normal force at 0 (vanedem contact.clamp_normal, LIGGGHTS "
                         "limitForce; LAMMPS' gran/hooke/history has no such option)")
    a = ap.parse_args()
    if a.reps is None:
        a.reps = 3 if a.scaling or a.lammps_scaling else 5
    for exe in (["liggghts"] if "liggghts" in a.codes and not a.scaling and not a.lammps_scaling else []) + \
               (["lmp"] if "lammps" in a.codes and not a.scaling and not a.lammps_scaling else []):
        if shutil.which(exe) is None:
            sys.exit(f"run_bench: {exe} not found (apt-get install -y liggghts lammps)")
    a.workdir = os.path.abspath(a.workdir)
    if ("vanedem" in a.codes or a.scaling or a.lammps_scaling) and not a.tune:
        if not os.access(a.vanedem, os.X_OK):
            sys.exit(f"run_bench: {a.vanedem} not found; build the engine first")
        # a copy, so that a rebuild during the bench cannot change the binary under it
        os.makedirs(a.workdir, exist_ok=True)
        copy = os.path.join(a.workdir, "vanedem")
        shutil.copy2(a.vanedem, copy)
        a.vanedem = copy
    if a.tune:
        return tune(a)
    if a.lammps_scaling:
        sys.path.insert(0, HERE)
        import lammps_scaling
        return lammps_scaling.main(a)
    return scaling(a) if a.scaling else comparison(a)


if __name__ == "__main__":
    sys.exit(main())
