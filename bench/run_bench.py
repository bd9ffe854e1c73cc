#!/usr/bin/python3
"""Speed bench (issue 4): vanedem against LIGGGHTS and LAMMPS on the same run.

  bench/run_bench.py [--reps 5] [--duration 0.05] [--codes vanedem,liggghts,lammps]
  bench/run_bench.py --scaling [--reps 3] [--scaling-duration 0.02] [--counts 1500,15000,150000]
                     [--threads 1,2]
  bench/run_bench.py --tune [--duration 0.05]      (the settings of LIGGGHTS and LAMMPS)
  bench/run_bench.py --friction-table [--packings 3] [--duration 0.08]
                     [--cases 0.3:free,0.5:free,0.8:free,0.3:blocked,0.8:blocked]
  bench/run_bench.py --single-bead [--duration 0.02] [--cases ...]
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
Its denominator follows vanedem's engine: Sum N over the pressing contacts (N > 0), SPEC's mu_eff
since issue 13, when vanedem's file has the attribute mu_eff_all_mean (engines of issue 13 on) or
vanedem is not run; Sum N over all touching contacts with an older engine, whose mu_eff_mean is
that ratio.

Friction table (issue 13, item 6): for each of --packings packings (seeds 1..n, or from --first-packing on; the same packing
for the three codes and every case) and each case (mu = bead/vane friction, rotations free or
blocked; mu' = 0.2, 500 rpm, --duration 0.08 s), vanedem, LIGGGHTS and LAMMPS in turn (the order
rotating from run to run). Printed: mu_eff = Sum|T| / Sum N over the pressing bead-vane contacts
(N > 0) in the probe (vanedem: its attribute mu_eff_mean, which is that ratio from issue 13 on,
and the ratio over all touching contacts before), and Rs (SPEC Eq. 8; vanedem: the attribute
sliding_ratio_mean; the others: the same per-bead ratio summed and counted over the probe's
beads, see the decks), per code the mean over the packings with its standard error (the larger
of (a) and (b) above), the mean of LIGGGHTS and LAMMPS with its error, vanedem minus that mean
(paired by packing) with its error, and whether that difference is within 2 standard errors and
within 0.005; then the same for the ratio with Sum N over all touching contacts. Blocked
rotations: vanedem run.rotations = false; LIGGGHTS and LAMMPS integrate with fix nve instead of
fix nve/sphere (positions and velocities only), and the script stops if a blocked run's largest
|omega|^2 (sampled with the probe) or vanedem's E_rot is not exactly 0. Every run's numbers go to
WORKDIR/friction_table.json; --from-record FILE prints the tables from it again.
--friction-when-pulling runs vanedem with the other codes' Coulomb rule for a contact whose
dashpot pulls (N < 0: |T| <= mu |N|, where SPEC sets T = 0; contact.friction_when_pulling), so
that the three codes run one model; the third table then compares the ratios over all touching
contacts, the pulling ones' |T| counted, which are the same quantity in the three.

Single-bead check: one bead next to the vane, moving with it, in the three codes (--cases as for
the friction table, the probe the whole vane, sampled every 10 steps): T/N and Rs must agree step
by step (the motion is not chaotic); a check of the decks' probe and of the blocked rotations.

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
import json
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
DT_FRACTION = 0.02               # dt = tc/50, SPEC's default; --dt-fraction changes it (friction table)
DT = TC * DT_FRACTION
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
    """fix ave/time output of the decks, one row every PROBE_EVERY steps: step, Sum|T|, Sum N,
    contacts, Sum|T| and Sum N over the contacts with N > 0, Sum Rs, Rs count, max |omega|^2."""
    a = np.loadtxt(path, comments="#", ndmin=2)
    if a.shape[1] < 9:
        sys.exit(f"run_bench: {path} has {a.shape[1]} columns, the decks write 9")
    return dict(T=a[:, 1], N=a[:, 2], Tpos=a[:, 4], Npos=a[:, 5], rs_sum=a[:, 6],
                rs_count=a[:, 7], spin2_max=a[:, 8])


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
        self.made = set()

    def mesh(self, nx, nz):
        # written afresh by each invocation (once), never taken from an earlier one
        path = os.path.join(self.wd, f"vane_{nx}x{nz}.stl")
        if path not in self.made:
            subprocess.run([PY, os.path.join(HERE, "vane_stl.py"), path, "--length", str(LP),
                            "--zmin", str(ZMIN), "--zmax", str(ZMAX), "--nx", str(nx),
                            "--nz", str(nz)], check=True)
            self.made.add(path)
        return path

    def packing(self, seed):
        prefix = os.path.join(self.wd, f"packing{seed}")
        if prefix not in self.made:
            # the data file's box: the beads' bounding box plus a margin; with boundary m both
            # codes grow the domain from it as the beads spread. Written afresh by each
            # invocation (once), never taken from an earlier one.
            subprocess.run([PY, os.path.join(HERE, "gen_packing.py"), prefix, "-n", "1500",
                            "--seed", str(seed), "--domain", "0.11", "-0.001", "0.08"],
                           check=True, stderr=subprocess.DEVNULL)
            self.made.add(prefix)
        return prefix

    def vanedem_run(self, prefix, tag, duration, mu=MU_WALL, rotations=True, sets=()):
        out = os.path.join(self.wd, f"{tag}.h5")
        cmd = [self.vanedem, "run", os.path.join(HERE, "bench.toml"),
               "--set", f'particles.file="{prefix}.csv"', "--set", f"run.duration={duration}",
               "--set", f"contact.clamp_normal={'true' if self.a.clamp else 'false'}",
               "--set", f"contact.mu_wall={mu!r}",
               "--set", f"run.rotations={'true' if rotations else 'false'}"]
        cmd += ["--set", f"run.dt_fraction={getattr(self.a, 'dt_fraction', DT_FRACTION)!r}"]
        if getattr(self.a, "friction_when_pulling", False):   # the other codes' Coulomb rule
            cmd += ["--set", "contact.friction_when_pulling=true"]
        for x in sets:
            cmd += ["--set", x]
        cmd += ["-o", out, "--quiet"]
        wall, cpu = run_cmd(cmd, os.path.join(self.wd, f"{tag}.log"), self.wd, self.a.cpu)
        with h5py.File(out, "r") as f:
            at = f.attrs
            self.check_params(at, mu, rotations)
            s = f["series"]
            T, N = s["probe_sum_T"][1:], s["probe_sum_N"][1:]
            mu_b, se = ratio_and_se(T, N, self.a.blocks)
            # Engines of issue 13 and later: mu_eff_mean and probe_sum_T / probe_sum_N are over
            # the pressing contacts (N > 0), the all-contacts ratio is mu_eff_all_mean (series
            # probe_sum_T_all, probe_sum_N_all). Before: mu_eff_mean is over all the touching
            # contacts (T = 0 where N <= 0), i.e. the other codes' Sum|T|(N > 0) / Sum N.
            pressing = "mu_eff_all_mean" in at
            if pressing:
                mu_all = float(at["mu_eff_all_mean"])
                if "probe_sum_T_all" in s and "probe_sum_N_all" in s:
                    _, se_all = ratio_and_se(s["probe_sum_T_all"][1:], s["probe_sum_N_all"][1:],
                                             self.a.blocks)
                else:
                    se_all = float("nan")   # (the series not written: no batch means)
            else:
                mu_all, se_all = float(at["mu_eff_mean"]), se
            # Rs: the exact mean is the attribute; its batch-means error from the per-row means,
            # weighted by the row's mean contact count (the (step, bead) samples per row are not
            # stored; the beads slower than 1 mm/s that Rs leaves out are few)
            rs_row = np.asarray(s["probe_sliding_ratio"][1:], float)
            w = np.asarray(s["probe_contacts"][1:], float)
            ok = np.isfinite(rs_row)
            _, rs_se = ratio_and_se(np.where(ok, rs_row * w, 0.0), np.where(ok, w, 0.0),
                                    self.a.blocks)
            # blocked rotations: the rotational energy must stay exactly zero
            erot = float(np.max(np.abs(s["E_rot"][:])))
            # SPEC: T = 0 when N <= 0, so the raw and the N > 0 sums are the same here
            res = dict(loop=float(at["wall_time"]), process=wall, cpu=cpu, steps=int(at["steps"]),
                       beads=int(at["bead_count"]), mu=float(at["mu_eff_mean"]), mu_blocks=mu_b,
                       mu_raw=mu_all, se=se, mu_press=float(at["mu_eff_mean"]) if pressing
                       else float("nan"), se_press=se if pressing else float("nan"),
                       mu_allN=mu_all, se_allN=se_all, pressing=pressing,
                       rs=float(at["sliding_ratio_mean"]), rs_se=rs_se, spin_check=erot,
                       xmean=float(s["x_mean"][-1]))
            if self.a.keep_series:
                res["series"] = {k: np.asarray(s[k][:]) for k in s.keys()}
        if not self.a.keep:
            os.remove(out)
        return res

    def check_params(self, at, mu, rotations):
        want = {"contact.kt_resolved": KT, "contact.bn_pair": BN_PAIR, "contact.bn_wall": BN_WALL,
                "run.dt_resolved": DT, "particles.mass": MASS, "contact.mu_wall": mu,
                "contact.mu_bead": MU_BEAD, "vane.rpm": RPM, "contact.kn": KN}
        for k, v in want.items():
            got = float(at[k])
            if abs(got - v) > 1e-9 * abs(v):
                sys.exit(f"run_bench: vanedem resolved {k} = {got}, the decks use {v}")
        pulling = bool(getattr(self.a, "friction_when_pulling", False))
        if bool(at.get("contact.friction_when_pulling", False)) != pulling:
            sys.exit(f"run_bench: vanedem ran with contact.friction_when_pulling = "
                     f"{at.get('contact.friction_when_pulling', False)}, asked {pulling}")
        if bool(at["run.rotations"]) != rotations:
            sys.exit(f"run_bench: vanedem ran with run.rotations = {at['run.rotations']}")
        self.checked = True
        self.revision = f"{at['engine_version']} ({at['source_revision']})"

    def common_vars(self, duration, probefile, mu=MU_WALL, rotations=True, probe=PROBE,
                    every=PROBE_EVERY):
        return {"kn": KN, "kt": KT, "mup": MU_BEAD, "muw": mu, "period": PERIOD, "dt": DT,
                "nsteps": nsteps_for(duration), "pxlo": probe[0], "pxhi": probe[1],
                "pzlo": probe[2], "pzhi": probe[3], "every": every, "probefile": probefile,
                "rot": 1 if rotations else 0}

    def external(self, exe, deck, prefix, tag, duration, extra, mu=MU_WALL, rotations=True,
                 probe=PROBE, every=PROBE_EVERY):
        probefile = f"{tag}.probe"
        v = self.common_vars(duration, probefile, mu, rotations, probe, every)
        v.update(extra)
        v["data"] = prefix + ".data"
        cmd = [exe, "-in", os.path.join(HERE, deck), "-echo", "none",
               "-log", f"{tag}.log"]
        for k, val in v.items():
            cmd += ["-var", k, repr(val) if isinstance(val, float) else str(val)]
        log = os.path.join(self.wd, f"{tag}.log")
        wall, cpu = run_cmd(cmd, os.path.join(self.wd, f"{tag}.out"), self.wd, self.a.cpu)
        loop, steps, xm = loop_time(log)
        p = read_probe_file(os.path.join(self.wd, probefile))
        # SPEC's mu_eff: |T| and N of the pressing contacts (N > 0) only. mu_allN: |T| of the
        # pressing contacts over N of all (vanedem's ratio before issue 13: T = 0 where N <= 0);
        # mu_raw: this code's own Sum|T| / Sum N (it caps |T| at mu |N| also where N < 0)
        mu_press, se_press = ratio_and_se(p["Tpos"], p["Npos"], self.a.blocks)
        mu_allN, se_allN = ratio_and_se(p["Tpos"], p["N"], self.a.blocks)
        mu_raw, se_raw = ratio_and_se(p["T"], p["N"], self.a.blocks)
        rs, rs_se = ratio_and_se(p["rs_sum"], p["rs_count"], self.a.blocks)
        return dict(loop=loop, process=wall, cpu=cpu, steps=steps, beads=1500, mu=mu_allN,
                    mu_blocks=mu_allN, mu_raw=mu_raw, se_raw=se_raw, se=se_allN, mu_press=mu_press,
                    se_press=se_press, mu_allN=mu_allN, se_allN=se_allN, rs=rs, rs_se=rs_se,
                    spin_check=float(p["spin2_max"].max()), xmean=xm, probe=p,
                    steps_col=np.loadtxt(os.path.join(self.wd, probefile), ndmin=2)[:, 0])

    def liggghts_run(self, prefix, tag, duration, mu=MU_WALL, rotations=True, **kw):
        return self.external("liggghts", "in.vane.liggghts", prefix, tag, duration,
                             {"mesh": self.mesh(*self.lig["mesh"]), "bnp": BN_PAIR,
                              "bnw": BN_WALL, "skin": self.lig["skin"], "bnd": self.lig["bnd"],
                              "lim": "on" if self.a.clamp else "off"}, mu, rotations, **kw)

    def lammps_run(self, prefix, tag, duration, mu=MU_WALL, rotations=True, **kw):
        return self.external("lmp", "in.vane.lammps", prefix, tag, duration,
                             {"gnp": BN_PAIR / (MASS / 2.0), "gnw": BN_WALL / MASS, "Lp": LP,
                              "zmin": ZMIN, "zmax": ZMAX, "thick": 10 * R,
                              "skin": self.lmp["skin"], "bnd": self.lmp["bnd"]}, mu, rotations,
                             **kw)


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
            press = (f", pressing {x['mu_press']:.4f}" if math.isfinite(x["mu_press"]) else "")
            print(f"rep {k} {c:9s} loop {x['loop']:8.3f} s  process {x['process']:8.3f} s "
                  f"(cpu {x['cpu']:8.3f} s)  steps {x['steps']}  mu_eff {fmt_mu(x['mu'], x['se'])}"
                  f" (raw {x['mu_raw']:.4f}{press})  x_mean(end) {x['xmean'] / R:7.2f} R", flush=True)

    # Which mu_eff is compared: SPEC's (pressing contacts only, N > 0, in numerator and
    # denominator) when vanedem's engine records it (issue 13) or vanedem is not run; with an
    # older engine, whose mu_eff_mean divides by the N of all touching contacts, the other codes'
    # Sum|T|(N > 0) / Sum N, which is the same ratio.
    pressing = "vanedem" not in codes or res["vanedem"][0]["pressing"]
    if pressing:
        for c in codes:
            if c != "vanedem":
                for x in res[c]:
                    x["mu"], x["se"] = x["mu_press"], x["se_press"]
    print()
    print("mu_eff compared: " + ("Sum|T| / Sum N over the pressing contacts (N > 0)" if pressing
                                 else "Sum|T|(N > 0) / Sum N(all touching contacts): vanedem's "
                                      "mu_eff_mean before issue 13"))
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


# ---------------------------------------------------------------------------------------------
# the friction table (issue 13, item 6)

CODE_NAMES = {"vanedem": "vanedem", "liggghts": "LIGGGHTS", "lammps": "LAMMPS"}


def parse_cases(text):
    """'0.3:free,0.8:blocked' -> [(0.3, True), (0.8, False)] (mu, rotations free)."""
    cases = []
    for item in text.split(","):
        mu, _, kind = item.partition(":")
        if kind not in ("free", "blocked"):
            sys.exit(f"run_bench: --cases item {item!r}: write MU:free or MU:blocked")
        cases.append((float(mu), kind == "free"))
    return cases


def mean_and_se(values, ses):
    """Mean over the packings of per-packing values, and its standard error: the larger of the
    spread over the packings (std / sqrt(n)) and the within-run batch-means errors combined
    (sqrt(sum se^2) / n). Returns (mean, se, se_packings, se_blocks)."""
    v = np.asarray(values, float)
    e = np.asarray(ses, float)
    n = len(v)
    se_rep = v.std(ddof=1) / math.sqrt(n) if n > 1 else float("nan")
    se_blk = math.sqrt(np.nansum(e ** 2)) / n
    se = max(se_rep, se_blk) if math.isfinite(se_rep) else se_blk
    return float(v.mean()), se, se_rep, se_blk


def friction_table(args):
    r = Runner(args)
    codes = [c for c in ("vanedem", "liggghts", "lammps") if c in args.codes.split(",")]
    fns = {"vanedem": r.vanedem_run, "liggghts": r.liggghts_run, "lammps": r.lammps_run}
    cases = parse_cases(args.cases)
    n = args.packings
    first = args.first_packing
    t_start = time.perf_counter()
    print(f"# friction table (issue 13, item 6): {RPM} rpm, mu' = {MU_BEAD}, probe x in "
          f"[{PROBE[0] / R:.0f} R, {PROBE[1] / R:.0f} R], z in [{PROBE[2] / R:.0f} R, "
          f"{PROBE[3] / R:.0f} R], {args.duration} s ({nsteps_for(args.duration)} steps of dt = "
          f"tc/{1 / args.dt_fraction:g} = {DT:.6e} s), {n} packings (seeds {first}-{first + n - 1}), the other codes sampled every "
          f"{PROBE_EVERY} steps, vanedem every step", flush=True)
    print(f"# cases: " + ", ".join(f"mu = {mu} {'free' if free else 'blocked'}"
                                   for mu, free in cases), flush=True)
    print(f"# load average at the start: {' '.join(f'{x:.2f}' for x in os.getloadavg())} "
          f"(on {os.cpu_count()} cores)", flush=True)
    res = {(c, case): [] for c in codes for case in cases}
    run_no = 0
    for k in range(first, first + n):
        prefix = r.packing(k)
        for case in cases:
            mu, free = case
            order = codes[run_no % len(codes):] + codes[:run_no % len(codes)]   # no code always first or last
            run_no += 1
            for c in order:
                tag = f"ft_mu{mu}_{'free' if free else 'blocked'}_{c}_{k}"
                x = fns[c](prefix, tag, args.duration, mu, free)
                if not free and x["spin_check"] != 0.0:
                    sys.exit(f"run_bench: {c} with rotations blocked (run {tag}): "
                             f"{'E_rot' if c == 'vanedem' else 'max |omega|^2'} reached "
                             f"{x['spin_check']:.3e}, not 0")
                res[c, case].append(x)
                print(f"packing {k} mu = {mu} {'free   ' if free else 'blocked'} {c:9s} "
                      f"loop {x['loop']:7.2f} s  mu_eff "
                      f"{fmt_mu(x['mu'], x['se']) if c == 'vanedem' else fmt_mu(x['mu_press'], x['se_press'])}"
                      f"  (N of all contacts: {fmt_mu(x['mu_allN'], x['se_allN'])})  "
                      f"Rs {fmt_mu(x['rs'], x['rs_se'])}", flush=True)
    elapsed = time.perf_counter() - t_start
    # the record of every run, beside the runs' files: --from-record prints the tables from it
    keys = ("loop", "cpu", "steps", "mu", "se", "mu_press", "se_press", "mu_allN", "se_allN",
            "mu_raw", "se_raw", "rs", "rs_se", "spin_check", "xmean", "pressing")
    record = dict(revision=getattr(r, "revision", "vanedem not run"), duration=args.duration, dt_fraction=args.dt_fraction,
                  friction_when_pulling=args.friction_when_pulling,
                  packings=n, seeds=list(range(first, first + n)), blocks=args.blocks,
                  cases=[[mu, free] for mu, free in cases], minutes=elapsed / 60,
                  load_end=list(os.getloadavg()), date=time.strftime("%Y-%m-%d %H:%M %Z"),
                  runs={f"{c} {mu!r} {'free' if free else 'blocked'}":
                        [{k: x[k] for k in keys if k in x} for x in res[c, (mu, free)]]
                        for c in codes for mu, free in cases})
    path = os.path.join(r.wd, "friction_table.json")
    with open(path, "w") as f:
        json.dump(record, f, indent=1)
    print(f"\nrecord of the runs: {path}")
    print(f"load average at the end: {' '.join(f'{x:.2f}' for x in os.getloadavg())} "
          f"(on {os.cpu_count()} cores); {len(cases) * n * len(codes)} runs in {elapsed / 60:.1f} min")
    if len(codes) < 3:
        print(f"runs of {', '.join(codes)} only: put them together with a record of the other codes' "
              f"runs of the same packings: --from-record THAT.json {path}")
        return 0
    return friction_report(record)


def record_codes(record):
    """The codes whose runs a friction-table record holds."""
    return list(dict.fromkeys(k.split()[0] for k in record["runs"]))


def record_seeds(record):
    """The seeds of a record's packings (records of before --first-packing: 1 .. packings)."""
    return list(record.get("seeds", range(1, record["packings"] + 1)))


def merge_records(records):
    """One record of the runs of several (--from-record A.json B.json ...). Records of the same
    packings (the same seeds) are put together code by code: a code's runs come from the last of
    them that has that code, so that vanedem's runs of a newer engine (--friction-table --codes
    vanedem) replace an older record's beside the other codes' runs of that record (LIGGGHTS' and
    LAMMPS' runs of a packing do not depend on vanedem). Records of different packings are then
    put one after the other, over the cases they all have. They must be runs of the same
    duration and time step, and vanedem's runs of one Coulomb rule."""
    first = records[0]
    defaults = dict(dt_fraction=DT_FRACTION)  # (records of before --dt-fraction have none)
    for r in records[1:]:
        for key in ("duration", "dt_fraction", "blocks"):
            x, y = first.get(key, defaults.get(key)), r.get(key, defaults.get(key))
            if x != y:
                sys.exit(f"run_bench: the records differ in {key} ({x} and {y})")
    groups = {}   # seeds -> the record of those packings, put together code by code
    for r in records:
        g = groups.setdefault(tuple(record_seeds(r)), dict(r, runs={}, sources={}))
        for c in record_codes(r):
            g["runs"] = {k: v for k, v in g["runs"].items() if k.split()[0] != c}
            g["runs"].update({k: v for k, v in r["runs"].items() if k.split()[0] == c})
            g["sources"][c] = r
    merged = []
    for g in groups.values():
        if "vanedem" in g["sources"]:
            v = g["sources"]["vanedem"]
            g["revision"] = v["revision"]
            g["friction_when_pulling"] = v.get("friction_when_pulling", False)
        merged.append(g)
    all_seeds = [x for g in merged for x in record_seeds(g)]
    if len(set(all_seeds)) != len(all_seeds):
        sys.exit(f"run_bench: the records share some packings but not all (seeds {sorted(all_seeds)})")
    rules = {g.get("friction_when_pulling", False) for g in merged}
    if len(rules) > 1:
        sys.exit("run_bench: the records' vanedem runs differ in contact.friction_when_pulling")
    keys = [k for k in merged[0]["runs"] if all(k in g["runs"] for g in merged)]
    cases = [c for c in first["cases"]
             if all(f"{code} {float(c[0])!r} {'free' if c[1] else 'blocked'}" in keys
                    for code in ("vanedem", "liggghts", "lammps"))]
    if not cases:
        sys.exit("run_bench: the records have no case that all three codes ran on all their packings")
    out = dict(first, revision=" + ".join(dict.fromkeys(g["revision"] for g in merged)),
               friction_when_pulling=rules.pop(), packings=len(all_seeds), seeds=all_seeds,
               cases=cases, minutes=sum(r["minutes"] for r in records),
               date=" + ".join(dict.fromkeys(r["date"] for r in records)),
               runs={k: [x for g in merged for x in g["runs"][k]] for k in keys})
    return out


def friction_report(record):
    """The friction table's Markdown tables, from the record of its runs."""
    codes = ["vanedem", "liggghts", "lammps"]
    cases = [(float(mu), bool(free)) for mu, free in record["cases"]]
    res = {(c, case): record["runs"][f"{c} {case[0]!r} {'free' if case[1] else 'blocked'}"]
           for c in codes for case in cases}
    n = record["packings"]
    pressing = res["vanedem", cases[0]][0]["pressing"]
    print()
    print(f"vanedem {record['revision']}; its mu_eff_mean is "
          + ("over the pressing contacts (N > 0), as SPEC" if pressing else
             "over ALL the touching contacts (the engine before issue 13): its mu_eff column is "
             "not SPEC's pressing-contact ratio; compare the third table"))
    pulling = record.get("friction_when_pulling", False)
    print("vanedem's Coulomb rule for a contact whose dashpot pulls (N < 0): "
          + ("|T| <= mu |N|, the other codes' (contact.friction_when_pulling = true)" if pulling
             else "T = 0, SPEC's (the other codes cap |T| at mu |N| there)"))
    print(f"{record['date']}: {len(cases) * n * 3} runs of {record['duration']} s at dt = "
          f"tc/{1 / record.get('dt_fraction', DT_FRACTION):g} in {record['minutes']:.1f} min")

    def table(title, key, sekey):
        rows = []
        for case in cases:
            mu, free = case
            st = {}
            for c in codes:
                xs = res[c, case]
                st[c] = mean_and_se([x[key] for x in xs], [x[sekey] for x in xs])
            v = np.array([x[key] for x in res["vanedem", case]])
            ev = np.array([x[sekey] for x in res["vanedem", case]])
            li = np.array([x[key] for x in res["liggghts", case]])
            el = np.array([x[sekey] for x in res["liggghts", case]])
            la = np.array([x[key] for x in res["lammps", case]])
            ea = np.array([x[sekey] for x in res["lammps", case]])
            # the two other codes' mean, per packing; vanedem's paired difference from it
            m = mean_and_se((li + la) / 2, np.sqrt(el ** 2 + ea ** 2) / 2)
            d = mean_and_se(v - (li + la) / 2, np.sqrt(ev ** 2 + (el ** 2 + ea ** 2) / 4))
            dla = mean_and_se(li - la, np.sqrt(el ** 2 + ea ** 2))
            rows.append(dict(case=f"{mu:g} {'free' if free else 'blocked'}", st=st, m=m, d=d,
                             dla=dla, noise=abs(d[0]) <= 2 * d[1], tol=abs(d[0]) <= 0.005))
        print()
        print(title)
        print()
        print("| case (μ, rotations) | vanedem | LIGGGHTS | LAMMPS | mean of LIGGGHTS and LAMMPS "
              "| vanedem − mean | within noise (2 SE) | within 0.005 | LIGGGHTS − LAMMPS |")
        print("|---|---|---|---|---|---|---|---|---|")
        for w in rows:
            cells = [f"{w['st'][c][0]:.4f} ± {w['st'][c][1]:.4f}" for c in codes]
            print(f"| {w['case']} | " + " | ".join(cells) +
                  f" | {w['m'][0]:.4f} ± {w['m'][1]:.4f} | {w['d'][0]:+.4f} ± {w['d'][1]:.4f} | "
                  f"{'yes' if w['noise'] else '**no**'} | {'yes' if w['tol'] else '**no**'} | "
                  f"{w['dla'][0]:+.4f} ± {w['dla'][1]:.4f} |")
        print()
        print("The two estimates of each standard error (spread over the packings / batch means "
              "within the runs):")
        print()
        print("| case | vanedem | LIGGGHTS | LAMMPS | mean of the two | vanedem − mean | "
              "within 2 SE of the packings' spread alone |")
        print("|---|---|---|---|---|---|---|")
        for w in rows:
            cells = [f"{e[2]:.4f} / {e[3]:.4f}" for e in [w["st"][c] for c in codes] +
                     [w["m"], w["d"]]]
            print(f"| {w['case']} | " + " | ".join(cells) +
                  f" | {'yes' if abs(w['d'][0]) <= 2 * w['d'][2] else 'no'} |")
        return rows

    print("\n<!-- markdown tables -->")
    print(f"Means of {n} packings ± standard error (the larger of the spread over the packings "
          f"and the within-run batch means over {record['blocks']} time blocks); differences "
          f"paired by packing; within noise: |vanedem − mean| ≤ 2 SE of that difference.")
    # vanedem's column: its mu_eff_mean whatever its engine's definition (the script reads
    # nothing else); the other codes': their pressing-contact ratio
    for (c, case), xs in res.items():
        for x in xs:
            x["t1"], x["t1_se"] = (x["mu"], x["se"]) if c == "vanedem" else (x["mu_press"],
                                                                             x["se_press"])
    t1 = table("μeff = Σ|T| / ΣN over the pressing bead-vane contacts (N > 0) in the probe"
               + ("" if pressing else " (vanedem: its mu_eff_mean, over ALL touching contacts: "
                                      "the engine before issue 13)"), "t1", "t1_se")
    t2 = table("Rs, mean over the (sample, bead) pairs of the beads touching the vane in the probe "
               "(|ẋ| ≥ 1 mm/s)", "rs", "rs_se")
    if pulling:
        # vanedem's all-contacts ratio now counts the pulling contacts' |T| as the others' raw
        # Sum|T| / Sum N does: the same quantity under the same rule
        # (records of before se_raw: the batch-means error of the ratio with the same Sum N and
        # the pressing contacts' |T|, as large within the noise)
        old_record = False
        for (c, case), xs in res.items():
            for x in xs:
                raw_se = x.get("se_raw", float("nan"))
                old_record |= c != "vanedem" and not math.isfinite(raw_se)
                x["t3"], x["t3_se"] = (x["mu_allN"], x["se_allN"]) if c == "vanedem" else (
                    x["mu_raw"], raw_se if math.isfinite(raw_se) else x["se_allN"])
        table("μeff = Σ|T| / ΣN over all the touching contacts, the pulling ones' |T| (≤ μ|N|) "
              "counted (vanedem: mu_eff_all_mean; LIGGGHTS, LAMMPS: their raw ratio"
              + ("; their within-run errors those of Σ|T|(N > 0) / ΣN, the record having none of "
                 "the raw ratio's" if old_record else "") + ")", "t3", "t3_se")
    else:
        table("μeff with ΣN over all the touching contacts, |T| of the pressing ones "
              "(LIGGGHTS, LAMMPS: Σ|T|(N > 0) / ΣN; vanedem: "
              + ("mu_eff_all_mean" if pressing else "mu_eff_mean, the same ratio") + ")",
              "mu_allN", "se_allN")
    bad = [f"μeff {w['case']}" for w in t1 if not (w["noise"] and w["tol"])] + \
          [f"Rs {w['case']}" for w in t2 if not (w["noise"] and w["tol"])]
    print()
    print("target (vanedem within the noise of the two codes' mean and within 0.005, μeff and Rs): "
          + ("met in every case" if not bad else "NOT met in: " + "; ".join(bad)))
    return 0


def single_bead(args):
    """One bead on the vane, the three codes: mu_eff = T/N and Rs sample by sample.

    The bead starts at (50 R, R + 1 µm, 13 R) (vane frame = lab frame at t = 0), next to the vane,
    moving with it (lab velocity Omega z x r) without spin; the centrifugal force drives it out,
    the Coriolis force presses it on the vane, gravity pulls it down. Its motion is not chaotic,
    so the three codes must give the same T/N and Rs at the same steps, up to their time
    discretisations: a check of the decks' probe (N, |T|, the radial velocity relative to the vane,
    the spin relative to the vane) and of how each code blocks the rotations. The probe is the
    whole vane here, sampled every 10 steps."""
    r = Runner(args)
    args.keep_series = True
    cases = parse_cases(args.cases)
    prefix = os.path.join(r.wd, "single_bead")
    omega = 2.0 * math.pi / PERIOD
    # a micrometre off the vane: LIGGGHTS takes the mesh as at rest when it sets up the forces of
    # step 0, so that a bead touching it then would get a dashpot force of bn Omega x
    x0, y0, z0 = 50 * R, R + 1e-6, 13 * R
    v0 = (-omega * y0, omega * x0, 0.0)
    with open(prefix + ".csv", "w") as f:
        f.write("x,y,z,vx,vy,vz,wx,wy,wz\n")
        f.write(f"{x0!r},{y0!r},{z0!r},{v0[0]!r},{v0[1]!r},{v0[2]!r},0,0,0\n")
    with open(prefix + ".data", "w") as f:
        f.write("# one bead on the vane (bench/run_bench.py --single-bead)\n\n1 atoms\n2 atom types\n\n"
                "-0.3 0.3 xlo xhi\n-0.3 0.3 ylo yhi\n-0.001 0.08 zlo zhi\n\nAtoms\n\n"
                f"1 1 {2 * R!r} {RHO!r} {x0!r} {y0!r} {z0!r}\n\nVelocities\n\n"
                f"1 {v0[0]!r} {v0[1]!r} {v0[2]!r} 0 0 0\n")
    whole = (0.0, LP, ZMIN, ZMAX)
    every = 10
    sets = [f"probe.x_center={LP / 2!r}", f"probe.half_width={LP / 2!r}",
            f"probe.z_min={ZMIN!r}", f"probe.z_max={ZMAX!r}", f"output.series_interval={DT!r}"]
    print(f"# one bead from (50 R, R + 1 µm, 13 R), moving with the vane, {args.duration} s, "
          f"sampled every {every} steps", flush=True)
    print("| case | code | samples | mean T/N | mean Rs | max \\|ΔT/N\\| vs vanedem | "
          "max \\|ΔRs\\| vs vanedem | largest E_rot (J, vanedem), \\|ω\\|² (rad²/s², the others) | x at the end (R) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for mu, free in cases:
        name = f"{mu:g} {'free' if free else 'blocked'}"
        tag = f"sb_mu{mu}_{'free' if free else 'blocked'}"
        v = r.vanedem_run(prefix, tag + "_vanedem", args.duration, mu, free, sets)
        s = v["series"]
        vs = {}
        for i in range(1, len(s["time"])):
            step = int(round(s["time"][i] / DT))
            if step % every == 0 and s["probe_contacts"][i] > 0:
                vs[step] = (s["probe_sum_T"][i] / s["probe_sum_N"][i], s["probe_sliding_ratio"][i])
        tn = np.array([a for a, _ in vs.values()])
        rs = np.array([b for _, b in vs.values()])
        print(f"| {name} | vanedem | {len(vs)} | {tn.mean():.5f} | {np.nanmean(rs):.5f} | | | "
              f"{v['spin_check']:.3g} | {v['xmean'] / R:.3f} |", flush=True)
        for c, fn in (("liggghts", r.liggghts_run), ("lammps", r.lammps_run)):
            x = fn(prefix, f"{tag}_{c}", args.duration, mu, free, probe=whole, every=every)
            p = x["probe"]
            dtn, drs, tns, rss = [], [], [], []
            for j, step in enumerate(x["steps_col"].astype(int)):
                if p["rs_count"][j] == 0 and p["Npos"][j] == 0:
                    continue
                t_n = p["Tpos"][j] / p["Npos"][j] if p["Npos"][j] > 0 else float("nan")
                r_s = p["rs_sum"][j] / p["rs_count"][j] if p["rs_count"][j] > 0 else float("nan")
                tns.append(t_n)
                rss.append(r_s)
                if step in vs:
                    dtn.append(abs(t_n - vs[step][0]))
                    drs.append(abs(r_s - vs[step][1]))
            print(f"| {name} | {CODE_NAMES[c]} | {len(tns)} | {np.nanmean(tns):.5f} | "
                  f"{np.nanmean(rss):.5f} | {np.nanmax(dtn):.2e} | {np.nanmax(drs):.2e} | "
                  f"{x['spin_check']:.3g} | {x['xmean'] / R:.3f} |", flush=True)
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
    ap.add_argument("--duration", type=float, default=None,
                    help="simulated time (s): 0.05, or 0.08 with --friction-table")
    ap.add_argument("--codes", default="vanedem,liggghts,lammps",
                    help="comma-separated; the first is the reference of the ratios. With "
                         "--friction-table, the codes to run (the record of some is put together "
                         "with another's of the same packings by --from-record)")
    ap.add_argument("--blocks", type=int, default=10, help="time blocks for the within-run noise")
    ap.add_argument("--scaling", action="store_true", help="the scaling mode (vanedem only)")
    ap.add_argument("--scaling-duration", type=float, default=0.02)
    ap.add_argument("--threads", default="1",
                    help="scaling mode: thread counts of vanedem to run, e.g. 1,2 (OpenMP builds)")
    ap.add_argument("--tune", action="store_true",
                    help="time LIGGGHTS and LAMMPS over their neighbour skin (and LIGGGHTS' mesh)")
    ap.add_argument("--counts", default="1500,15000,150000")
    ap.add_argument("--friction-table", action="store_true",
                    help="mu_eff and Rs of the three codes at several mu, rotations free and "
                         "blocked (issue 13)")
    ap.add_argument("--packings", type=int, default=3, help="--friction-table: packings per case")
    ap.add_argument("--dt-fraction", type=float, default=DT_FRACTION,
                    help="--friction-table: dt / tc for all three codes (0.02: tc/50, the default); "
                         "a smaller step shows whose time-step error a difference is")
    ap.add_argument("--first-packing", type=int, default=1,
                    help="--friction-table: the seed of the first packing (seeds first .. first + n - 1)")
    ap.add_argument("--friction-when-pulling", action="store_true",
                    help="--friction-table: vanedem with contact.friction_when_pulling = true, the "
                         "other codes' Coulomb rule for a contact whose dashpot pulls (|T| <= mu |N| "
                         "where N < 0; SPEC: T = 0), so that all three run the same model")
    ap.add_argument("--from-record", metavar="JSON", nargs="+", default=None,
                    help="print the friction table's tables again from the record a run of it "
                         "wrote (WORKDIR/friction_table.json), without running anything; several "
                         "records (of other packings) are put together, over the cases they share")
    ap.add_argument("--single-bead", action="store_true",
                    help="one bead on the vane in the three codes, --cases as for --friction-table: "
                         "a check of the probe and of the blocked rotations")
    ap.add_argument("--cases", default="0.3:free,0.5:free,0.8:free,0.3:blocked,0.8:blocked",
                    help="--friction-table: MU:free or MU:blocked, comma-separated")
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
    if a.dt_fraction != DT_FRACTION:
        if not a.friction_table:
            sys.exit("run_bench: --dt-fraction is for --friction-table")
        global DT
        DT = TC * a.dt_fraction
    if a.friction_when_pulling and not a.friction_table:
        sys.exit("run_bench: --friction-when-pulling is for --friction-table")
    if a.from_record:
        records = []
        for path in a.from_record:
            with open(path) as f:
                records.append(json.load(f))
        return friction_report(merge_records(records))
    if a.reps is None:
        a.reps = 3 if a.scaling or a.lammps_scaling else 5
    if a.duration is None:
        a.duration = 0.08 if a.friction_table else 0.02 if a.single_bead else 0.05
    a.keep_series = False
    if a.single_bead or (a.friction_table and a.codes == ap.get_default("codes")):
        a.codes = "vanedem,liggghts,lammps"
    if a.friction_table or a.single_bead:
        if a.packings < 2:
            sys.exit("run_bench: --friction-table needs --packings 2 or more (the noise)")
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
    if a.friction_table:
        return friction_table(a)
    if a.single_bead:
        return single_bead(a)
    if a.lammps_scaling:
        sys.path.insert(0, HERE)
        import lammps_scaling
        return lammps_scaling.main(a)
    return scaling(a) if a.scaling else comparison(a)


if __name__ == "__main__":
    sys.exit(main())
