"""vanedem export lammps -> LAMMPS under mpirun -> vanedem import lammps (docs/lammps.md).

The path runs end to end on small cases: the data file holds vanedem's packing bit for bit, the
deck's parameters are SPEC §3's (computed here from its formulas) and vanedem's resolved ones,
the imported file has the layout of docs/output-format.md without the series LAMMPS cannot give,
and the physics of the LAMMPS runs matches known answers: a single bead on the turning vane
(x ~ exp(lambda Omega t), as tests/cpp/test_single_bead_vane.cpp), the restitution of one impact
on the vane and between two beads, a bead's ballistic flight once it is out of reach, and the
mean effective friction of the paper's 1500-bead flow against vanedem's over three packings.

Skipped, with the reason, where LAMMPS (lmp) or mpirun is missing; CI installs them. The launcher
is $LAMMPS_RUN when set (e.g. "mpirun -np 2 lmp"), else mpirun -np 2 lmp (--allow-run-as-root as
root, ranks yielding when idle).
"""
import math
import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
ENGINE = Path(os.environ.get("VANEDEM", REPO / "build" / "bin" / "vanedem"))
PAPER = REPO / "experiments" / "paper.toml"
LMP, MPIRUN = shutil.which("lmp"), shutil.which("mpirun")

needs_lammps = pytest.mark.skipif(
    LMP is None or MPIRUN is None,
    reason="LAMMPS is not installed (lmp and mpirun: apt-get install lammps; tools/install-deps does)")


def launcher():
    if os.environ.get("LAMMPS_RUN"):
        return shlex.split(os.environ["LAMMPS_RUN"])
    # (OpenMPI's ranks poll while they wait, and slow each other down when the cores are shared, as
    # under make -j or beside other jobs: told to yield, two ranks on a busy machine run twice as fast)
    return (["mpirun"] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])
            + ["--mca", "mpi_yield_when_idle", "1", "-np", "2", "lmp"])


def vanedem(*args, check=True):
    if not ENGINE.exists():
        pytest.skip(f"{ENGINE} is not built (make engine)")
    r = subprocess.run([str(ENGINE), *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"vanedem {' '.join(map(str, args))}: {r.stderr}")
    return r


def sets(overrides):
    out = []
    for s in overrides:
        out += ["--set", s]
    return out


def lammps_run(experiment, directory, *overrides, export_args=()):
    """Export, run under mpirun, import: the path of the imported run file."""
    vanedem("export", "lammps", experiment, *sets(overrides), "-o", directory, *export_args)
    r = subprocess.run(launcher() + ["-in", "in.vanedem", "-log", "log.lammps", "-screen", "none"],
                       cwd=directory, capture_output=True, text=True, timeout=600)
    log = Path(directory) / "log.lammps"
    assert r.returncode == 0, (r.stdout + r.stderr)[-2000:] + (log.read_text()[-2000:] if log.exists() else "")
    out = Path(str(directory) + ".h5")
    vanedem("import", "lammps", directory, "-o", out)
    return out


def vanedem_run(experiment, out, *overrides):
    vanedem("run", experiment, *sets(overrides), "-o", out, "--quiet")
    return out


# ------------------------------------------------------------------ SPEC §3, from its formulas

R, RHO, KN, NU, E = 0.003, 1768.0, 75000.0, 0.3, 0.2
MASS = 4.0 / 3.0 * math.pi * R**3 * RHO
KT = 2 * (1 - NU) / (2 - NU) * KN
ZETA = abs(math.log(E)) / math.sqrt(math.pi**2 + math.log(E) ** 2)
BN_PAIR = 2 * math.sqrt(MASS / 2 * KN) * ZETA
BN_WALL = 2 * math.sqrt(MASS * KN) * ZETA
TC = math.pi / (math.sqrt(KN / (MASS / 2)) * math.sqrt(1 - ZETA**2))
DT = TC / 50
OMEGA = 500 * 2 * math.pi / 60


def deck_numbers(deck: str, command: str):
    """The numbers of the deck's first line starting with `command` (e.g. "pair_style")."""
    line = next(l for l in deck.splitlines() if l.startswith(command))
    return [float(t) for t in line.split() if re.fullmatch(r"[-+]?[0-9.]+(e[-+]?[0-9]+)?", t)]


# ------------------------------------------------------------------------------- small case

SMALL = ("particles.count=300", "run.duration=0.015", "output.snapshot_interval=0.005",
         "contact.mu_wall=0.3")


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """A 300-bead run of the paper's set-up (15 ms: the flow reaches the probe) through LAMMPS, and vanedem's of the same experiment."""
    if LMP is None or MPIRUN is None:
        pytest.skip("LAMMPS is not installed")
    root = tmp_path_factory.mktemp("lammps_small")
    return {"dir": root / "run", "lammps": lammps_run(PAPER, root / "run", *SMALL),
            "vanedem": vanedem_run(PAPER, root / "vanedem.h5", *SMALL)}


def read_data_file(path):
    """Atoms (id type diameter density x y z) and Velocities of a LAMMPS data file, as floats."""
    atoms, velocities, section = [], [], None
    for line in Path(path).read_text().splitlines():
        word = line.split("#")[0].strip()
        if word in ("Atoms", "Velocities"):
            section = word
            continue
        parts = line.split()
        if section and len(parts) in (7,) and parts[0].isdigit():
            (atoms if section == "Atoms" else velocities).append([float(p) for p in parts])
    return np.array(atoms), np.array(velocities)


@needs_lammps
def test_the_data_file_is_vanedems_packing_bit_for_bit(small):
    atoms, velocities = read_data_file(small["dir"] / "beads.data")
    with h5py.File(small["vanedem"]) as v, h5py.File(small["lammps"]) as l:
        packing = v["snapshots/initial_position"][:]
        assert np.array_equal(atoms[:, 0], np.arange(1, len(packing) + 1))
        assert np.array_equal(atoms[:, 4:7], packing)        # as written
        assert np.array_equal(l["snapshots/position"][0], packing)  # as LAMMPS holds them at t = 0
        assert np.array_equal(l["snapshots/initial_position"][:], packing)
    assert np.all(velocities[:, 1:] == 0.0)   # at rest, no spin (SPEC §2)
    # the bead mass LAMMPS computes from the diameter and density: SPEC's m
    assert np.allclose(4 / 3 * math.pi * (atoms[:, 2] / 2) ** 3 * atoms[:, 3], MASS, rtol=1e-14, atol=0)


@needs_lammps
def test_a_bead_file_with_velocities_and_spins_is_written_exactly(tmp_path):
    rng = np.random.default_rng(7)
    rows = [(0.01 + 0.007 * k, 0.004, 0.02, *rng.normal(size=6)) for k in range(5)]
    csv = tmp_path / "beads.csv"
    csv.write_text("x,y,z,vx,vy,vz,wx,wy,wz\n" + "".join(",".join(repr(float(v)) for v in r) + "\n" for r in rows))
    vanedem("export", "lammps", PAPER, "--set", f'particles.file="{csv}"', "-o", tmp_path / "d")
    atoms, velocities = read_data_file(tmp_path / "d" / "beads.data")
    expected = np.array(rows)
    assert np.array_equal(atoms[:, 4:7], expected[:, :3])
    assert np.array_equal(velocities[:, 1:7], expected[:, 3:9])
    # blocked rotations hold every spin at zero from the start, as vanedem does
    vanedem("export", "lammps", PAPER, "--set", f'particles.file="{csv}"', "--set", "run.rotations=false",
            "-o", tmp_path / "b")
    _, blocked = read_data_file(tmp_path / "b" / "beads.data")
    assert np.all(blocked[:, 4:7] == 0.0) and np.array_equal(blocked[:, 1:4], expected[:, 3:6])
    assert "fix             vd_integrate all nve " in (tmp_path / "b" / "in.vanedem").read_text()


@needs_lammps
def test_the_deck_has_spec_parameters_and_vanedems_resolved_ones(small):
    deck = (small["dir"] / "in.vanedem").read_text()
    kn, kt, gamma_pair, gamma_t, mu_bead, dampflag = deck_numbers(deck, "pair_style")
    wall = deck_numbers(deck, "fix             vd_vane0")
    (dt,) = deck_numbers(deck, "timestep")
    with h5py.File(small["vanedem"]) as f:
        a = dict(f.attrs)
    # SPEC §3 from its formulas; LAMMPS multiplies gamma_n by m* (m/2 for a pair, m at a wall)
    for got, want in [(kn, KN), (kt, KT), (gamma_pair * MASS / 2, BN_PAIR), (wall[0], KN), (wall[1], KT),
                      (wall[2] * MASS, BN_WALL), (dt, DT), (mu_bead, 0.2), (wall[4], 0.3)]:
        assert got == pytest.approx(want, rel=1e-12)
    assert gamma_t == 0 and dampflag == 0 and wall[3] == 0 and wall[5] == 0   # no tangential dashpot
    for got, key in [(kt, "contact.kt_resolved"), (gamma_pair * MASS / 2, "contact.bn_pair"),
                     (wall[2] * MASS, "contact.bn_wall"), (dt, "run.dt_resolved")]:
        assert got == pytest.approx(float(a[key]), rel=1e-12), key
    # the vane turns at Omega (rad/s) about +z
    theta = next(l for l in deck.splitlines() if l.startswith("variable        vd_theta equal"))
    assert float(theta.split()[-1].split("*")[0]) == pytest.approx(OMEGA, rel=1e-15)
    # the experiment's text and vanedem's version are in the deck, as comments
    assert "#| mu_wall = 0.2" in deck and f"vanedem {a['engine_version']}" in deck
    assert "#   --set contact.mu_wall=0.3" in deck


LAMMPS_SERIES = {"time", "theta", "probe_sum_T", "probe_sum_N", "probe_sum_Tx", "probe_sum_Tz",
                 "probe_contacts", "probe_sum_T_all", "probe_sum_N_all", "probe_contacts_all",
                 "probe_sliding_ratio", "E_trans", "E_rot", "x_mean", "beads_on_vane", "beads_left"}


@needs_lammps
def test_the_imported_file_has_the_layout_without_what_lammps_cannot_give(small):
    with h5py.File(small["lammps"]) as l, h5py.File(small["vanedem"]) as v:
        assert set(l["series"]) == LAMMPS_SERIES
        assert re.fullmatch(r"lammps \d+ \w+ \d{4}.*", l.attrs["engine"])
        assert "engine" not in v.attrs
        # every row of vanedem's series, at the same times
        assert np.array_equal(l["series/time"][:], v["series/time"][:])
        assert np.array_equal(l["snapshots/time"][:], v["snapshots/time"][:])
        for name in ("snapshots/position", "snapshots/velocity", "snapshots/spin", "snapshots/on_vane",
                     "exit/position", "exit/time"):
            assert l[name].shape == v[name].shape and l[name].dtype == v[name].dtype, name
        for key in v.attrs:   # the parameters and provenance vanedem writes, but the engine's own counters
            if key not in ("cpu_time", "threads", "max_overlap", "neighbour_builds", "wall_time"):
                assert key in l.attrs, key
        for key in ("experiment_toml", "overrides", "particles.seed", "contact.mu_wall", "run.dt_resolved"):
            assert l.attrs[key] == v.attrs[key], key
        # the flow has started in both, with the same beads (chaotic: only roughly the same)
        assert l["series/E_trans"][-1] == pytest.approx(v["series/E_trans"][-1], rel=0.1)
        assert l["series/beads_on_vane"][-1] > 0
    xmf = small["lammps"].with_suffix(".xmf")
    assert xmf.exists() and small["lammps"].name in xmf.read_text()
    shown = vanedem("show", small["lammps"]).stdout
    assert "engine                     lammps" in shown
    assert re.search(r"E_friction +\(missing\)  \(lammps .* cannot give it\)", shown)


@needs_lammps
def test_a_figure_needing_a_missing_series_says_which(small, tmp_path):
    sys.path.insert(0, str(REPO / "figures"))
    import vanedem_data as vd
    run = vd.RunData(small["lammps"])
    assert run.engine.startswith("lammps")
    assert vd.run_mu_eff(run) == pytest.approx(float(run["mu_eff_mean"]), rel=1e-12)
    with pytest.raises(vd.MissingSeries, match=r"no /series/pp_contacts: lammps .* cannot give it"):
        vd.sliding_share_per_bin(run)
    # figures/draw.py says so in one line and records it for make
    target = tmp_path / "runs" / "fig12"
    target.mkdir(parents=True)
    import catalog
    import sweeps
    use = catalog.FIGURES["fig11"]
    for r in sweeps.select(sweeps.runs(use.experiment), use.where):
        os.symlink(small["lammps"], target / f"{r.id}.h5")
    env = dict(os.environ, VANEDEM_RUNS=str(tmp_path / "runs"), VANEDEM_FIGURES_OUT=str(tmp_path / "out"))
    r = subprocess.run([sys.executable, str(REPO / "figures" / "draw.py"), "fig11", "--note", str(tmp_path / "n.txt")],
                       env=env, capture_output=True, text=True, cwd=REPO)
    assert r.returncode == 0, r.stderr
    assert r.stderr.strip().count("\n") == 0 and "no /series/pp_contacts" in r.stderr
    assert (tmp_path / "n.txt").read_text().startswith("not drawn:")


# ------------------------------------------------------------------------- what is refused

def test_what_lammps_cannot_express_is_refused_naming_the_key(tmp_path):
    r = vanedem("export", "lammps", PAPER, "--set", "contact.mu_wall=20000", "-o", tmp_path / "d", check=False)
    assert r.returncode == 2 and r.stderr.count("\n") == 1
    assert "--set: contact.mu_wall = 20000" in r.stderr and "LAMMPS cannot express it" in r.stderr
    assert not (tmp_path / "d").exists()
    r = vanedem("export", "lammps", PAPER, "-o", tmp_path / "d", "--probe-every", "40", check=False)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "--probe-every 40" in r.stderr
    r = vanedem("import", "lammps", tmp_path, "-o", tmp_path / "x.h5", check=False)
    assert r.returncode == 2 and "not a directory written by `vanedem export lammps`" in r.stderr


@needs_lammps
def test_the_spreader_options_make_a_deck_lammps_runs(tmp_path):
    """Three pitched vanes, the disc, the normal force clamped: LAMMPS accepts the deck, and a bead
    resting on the pitched face of vane 0 feels it along the pitched normal."""
    pitch = math.radians(-10)
    # a bead touching vane 0's pitched face at x' = 0.1, z' = 0.05 by 0.01 R, at rest, no gravity
    up = np.array([0, -math.sin(pitch), math.cos(pitch)])
    normal = np.array([0, math.cos(pitch), math.sin(pitch)])
    x = 0.1 * np.array([1, 0, 0]) + 0.05 * up + 0.99 * R * normal
    csv = tmp_path / "bead.csv"
    csv.write_text("x,y,z\n" + ",".join(repr(float(v)) for v in x) + "\n")
    out = lammps_run(PAPER, tmp_path / "spreader", "vane.count=3", "vane.pitch_deg=-10", "disc.enabled=true",
                     "disc.z=-0.1", "contact.clamp_normal=true", "vane.rpm=0", "gravity.g=[0,0,0]",
                     f'particles.file="{csv}"', "run.duration=1e-5", "output.snapshot_interval=1e-5",
                     "probe.x_center=0.1", "probe.z_min=0.04", "probe.z_max=0.06")
    deck = (tmp_path / "spreader" / "in.vanedem").read_text()
    assert deck.count("wall/gran/region hooke/history") == 4 and "limit_damping" in deck
    assert "prism" in deck and "region          vd_disc cylinder" in deck
    with h5py.File(out) as f:
        # N = Kn x overlap on the pitched face (the dashpot is idle at rest), in the probe
        n0 = f["series/probe_sum_N"][0]
        assert n0 == pytest.approx(KN * 0.01 * R, rel=1e-6)
        assert f["series/probe_contacts"][0] == 1
        v = f["snapshots/velocity"][-1][0]   # pushed off along the pitched normal
        assert np.dot(v, normal) > 0 and abs(np.dot(v, up)) < 1e-9 * np.linalg.norm(v)


# ------------------------------------------------------------------------- known answers

def single_bead(tmp_path, mu):
    """One bead at rest on the turning vane, no gravity (tests/cpp/test_single_bead_vane.cpp):
    lambda = d ln x / d(Omega t) over x in (0.4, 0.9) m, and T/N from the probe along its path."""
    x0 = 0.02
    csv = tmp_path / f"bead{mu}.csv"
    csv.write_text("x,y,z,vx,vy,vz,wx,wy,wz\n" + f"{x0!r},{R!r},0,0,{OMEGA * x0!r},0,0,0,{OMEGA!r}\n")
    out = lammps_run(PAPER, tmp_path / f"bead{mu}", f'particles.file="{csv}"', "gravity.g=[0,0,0]",
                     f"contact.mu_wall={mu}", "probe.x_center=0.65", "probe.half_width=0.25",
                     "probe.z_min=-0.01", "probe.z_max=0.01", "output.snapshot_interval=0")
    with h5py.File(out) as f:
        x, theta = f["series/x_mean"][:], f["series/theta"][:]
        window = (x > 0.4) & (x < 0.9)
        lam = np.polyfit(theta[window], np.log(x[window]), 1)[0]
        return lam, float(f.attrs["mu_eff_mean"]), f.attrs["end_reason"], f["exit/through_tip"][0]


@needs_lammps
@pytest.mark.parametrize("mu", [0.1, 0.5])
def test_a_single_bead_slides_or_rolls_out_as_theory_says(tmp_path, mu):
    lam, friction_ratio, end, tip = single_bead(tmp_path, mu)
    rolling = mu > 1 / (7 * math.sqrt(5 / 7))   # SPEC §6: a free bead rolls above 0.169
    want_lam = math.sqrt(5 / 7) if rolling else math.sqrt(1 + mu * mu) - mu
    want_ratio = 1 / (7 * math.sqrt(5 / 7)) if rolling else mu
    assert lam == pytest.approx(want_lam, rel=0.01)
    assert friction_ratio == pytest.approx(want_ratio, rel=0.01)
    assert end == "all beads left the vane" and tip == 1


def verlet_restitution(m_eff, bn, approach, gap, dt):
    """Restitution of a head-on impact of the linear spring-dashpot under LAMMPS' velocity Verlet,
    written out here (LAMMPS' Verlet: half kick, drift, forces from the new positions and the
    half-step velocities, half kick): the relative coordinate s (the gap, < 0 in contact) of reduced
    mass m_eff, N = Kn (-s) - bn ds/dt while s < 0."""
    s, v, f = gap, -approach, 0.0
    while True:
        v += 0.5 * dt * f / m_eff
        s += dt * v
        f = KN * -s - bn * v if s < 0 else 0.0
        v += 0.5 * dt * f / m_eff
        if s > gap:   # parted, and past where it started
            return v / approach


@needs_lammps
def test_restitution_of_one_impact_on_the_vane_and_between_two_beads(tmp_path):
    """Beads hit the static vane head-on at 1 m/s, and pairs of beads meet head-on at 1 m/s each, far
    from it, at two phases of the time steps (initial gaps): they rebound at e = 0.2 of the approach
    speed (SPEC §3: bn from e for m* = m at the vane, m/2 between beads). The dashpot's force jumps
    when the surfaces meet and part, inside a step (tests/cpp/test_restitution.cpp: e errs by up to
    2 zeta omega_0 dt), and it sees LAMMPS' half-step velocity, late by dt/2 (up to zeta omega_0 dt
    more): at dt = tc/200, e is within 3 zeta omega_0 dt of 0.2. At the default dt = tc/50 the
    errors are larger (up to 7 %) and are exactly those of LAMMPS' Verlet on the contact law,
    written out here (verlet_restitution)."""
    gaps = (0.11e-3, 0.17e-3)   # m
    rows = []
    for k, gap in enumerate(gaps):
        rows.append((0.2 + 0.1 * k, R + gap, 0.0, 0.0, -1.0, 0.0))                  # onto the vane
        x = 0.6 + 0.1 * k
        rows += [(x - R - gap / 2, 0.05, 0.0, 1.0, 0.0, 0.0), (x + R + gap / 2, 0.05, 0.0, -1.0, 0.0, 0.0)]
    csv = tmp_path / "beads.csv"
    csv.write_text("x,y,z,vx,vy,vz\n" + "".join(",".join(repr(v) for v in r) + "\n" for r in rows))
    omega_0 = {"vane": math.sqrt(KN / MASS), "pair": math.sqrt(KN / (MASS / 2))}
    for fraction in (0.005, 0.02):
        out = lammps_run(PAPER, tmp_path / f"impact{fraction}", f'particles.file="{csv}"', "gravity.g=[0,0,0]",
                         "vane.rpm=0", "contact.mu_wall=0", "contact.mu_bead=0", "run.duration=0.001",
                         "output.snapshot_interval=0.001", f"run.dt_fraction={fraction}")
        with h5py.File(out) as f:
            v = f["snapshots/velocity"][-1]   # the vane stands still: the vane frame is the lab frame
            dt = float(f.attrs["run.dt_resolved"])
        assert dt == pytest.approx(fraction * TC, rel=1e-12)
        for k, gap in enumerate(gaps):
            e = {"vane": v[3 * k, 1] / 1.0, "pair": (v[3 * k + 2, 0] - v[3 * k + 1, 0]) / 2.0}
            for kind, got in e.items():
                if fraction == 0.005:
                    assert got == pytest.approx(E, rel=3 * ZETA * omega_0[kind] * dt), (kind, gap)
                else:
                    m_eff, bn, approach = (MASS, BN_WALL, 1.0) if kind == "vane" else (MASS / 2, BN_PAIR, 2.0)
                    want = verlet_restitution(m_eff, bn, approach, gap, dt)
                    assert got == pytest.approx(want, rel=1e-9), (kind, gap)
                    assert got == pytest.approx(E, rel=0.08), (kind, gap)


@needs_lammps
def test_a_bead_out_of_reach_flies_on_ballistically(tmp_path):
    """A bead thrown past the vane's tip leaves the run once out of every surface's reach; the import
    continues its flight: its snapshots, energy and mean x are those of free flight under gravity."""
    x0, v0, g = np.array([0.5, 0.05, 0.0]), np.array([30.0, 0.0, 0.0]), np.array([0, 0, -9.81])
    csv = tmp_path / "bead.csv"
    csv.write_text("x,y,z,vx,vy,vz\n" + ",".join(repr(float(v)) for v in (*x0, *v0)) + "\n")
    out = lammps_run(PAPER, tmp_path / "flight", f'particles.file="{csv}"', "vane.rpm=0",
                     "run.duration=0.03", "output.snapshot_interval=0.005")
    log = (tmp_path / "flight" / "log.lammps").read_text()
    assert re.search(r"for \d+ steps with 0 atoms", log)   # removed from the LAMMPS run
    with h5py.File(out) as f:
        t = f["snapshots/time"][:]
        x = f["snapshots/position"][:, 0, :]
        np.testing.assert_allclose(x, x0 + np.outer(t, v0) + 0.5 * np.outer(t**2, g), rtol=0, atol=1e-9)
        ts, e = f["series/time"][:], f["series/E_trans"][:]
        np.testing.assert_allclose(e, 0.5 * MASS * ((v0**2).sum() + (g[2] * ts) ** 2), rtol=1e-9)
        np.testing.assert_allclose(f["series/x_mean"][:], x0[0] + v0[0] * ts, rtol=0, atol=1e-9)
        # it left the vanes' span (r > Lp = 0.99 m) at the first check after crossing it
        cross = (math.sqrt(0.99**2 - x0[1] ** 2) - x0[0]) / v0[0]
        assert cross <= f["exit/time"][0] <= cross + 10 * DT * 1.0001
        assert f["exit/through_tip"][0] == 1
        assert f["series/beads_left"][-1] == 1 and f["snapshots/left_vane"][-1, 0] == 1


def thermo_rows(log_text):
    """(step, atoms) of every thermo row of a LAMMPS log."""
    rows, columns = [], None
    for line in log_text.splitlines():
        words = line.split()
        if words[:2] == ["Step", "Atoms"]:
            columns = words
        elif columns and words and words[0].isdigit() and len(words) == len(columns):
            rows.append((int(words[0]), int(words[1])))
        elif words[:2] == ["Loop", "time"]:
            columns = None
    return rows


@needs_lammps
def test_beads_flung_past_the_reach_leave_the_lammps_run_within_a_check(tmp_path):
    """Beads flung from the tip leave LAMMPS' run once 2 cm beyond every surface's reach, at the
    first check (every 10 steps) after they pass it, however many pass at once: otherwise the
    cloud of flying beads grows LAMMPS' shrink-wrapped domain, and its bins, for the rest of the
    run. Forty beads thrown together past the still vane's tip at 30 m/s, one above another,
    pass the radius r = Lp + reach + 2 cm (the deck's region) at the same step."""
    count, y0, speed = 40, 0.05, 30.0
    zs = -0.2 + 3 * R * np.arange(count)   # m: 3 mm apart, inside the vane's height
    csv = tmp_path / "beads.csv"
    csv.write_text("x,y,z,vx,vy,vz\n" + "".join(f"0.5,{y0!r},{z!r},{speed!r},0.0,0.0\n" for z in zs))
    lammps_run(PAPER, tmp_path / "flung", f'particles.file="{csv}"', "vane.rpm=0",
               "run.duration=0.03", "output.snapshot_interval=0")
    deck = (tmp_path / "flung" / "in.vanedem").read_text()
    gone_radius = float(re.search(r"region\s+vd_gone_r cylinder z 0.0 0.0 (\S+)", deck).group(1))
    check_every = 10
    passing = math.ceil((math.sqrt(gone_radius**2 - y0**2) - 0.5) / speed / DT)   # the first step past it
    rows = thermo_rows((tmp_path / "flung" / "log.lammps").read_text())
    assert rows and rows[-1][0] > passing + 2 * check_every
    for step, atoms in rows:
        if step < passing:
            assert atoms == count, step
        elif step >= passing + check_every:
            assert atoms == 0, (step, atoms)


# ------------------------------------------------------------------- the paper's flow, 1500 beads

FLOW = ("contact.mu_wall=0.3", "run.duration=0.05", "output.snapshot_interval=0")


def mu_and_error(run, pressing_N):
    """Σ|T|/ΣN over the run's rows (each row weighted by its steps) and its batch-means standard
    error over 10 blocks of the rows where the probe has contacts."""
    s = run["series"]
    time = s["time"][:]
    w = np.zeros(time.shape)
    w[1:] = np.rint(np.diff(time) / run.attrs["run.dt_resolved"])
    T = s["probe_sum_T"][:] * w
    N = (s["probe_sum_N"][:] if pressing_N else s["probe_sum_N_all"][:]) * w
    mu = T.sum() / N.sum()
    rows = np.nonzero(N)[0]
    blocks = np.array_split(np.arange(rows[0], rows[-1] + 1), 10)
    Tb, Nb = np.array([T[b].sum() for b in blocks]), np.array([N[b].sum() for b in blocks])
    se = math.sqrt(((Tb - mu * Nb) ** 2).sum() / (10 * 9)) / Nb.mean()
    return mu, se


@needs_lammps
def test_mean_effective_friction_agrees_with_vanedem_within_the_noise(tmp_path):
    """The paper's flow (1500 beads, mu = 0.3, 0.05 s) on three packings: the paired differences of
    Σ|T|/ΣN between the codes lie within 2.5 standard errors of zero (the larger of the spread over
    the packings and the runs' own noise), and are small (< 0.02)."""
    diffs, errors = [], []
    for seed in (1, 2, 3):
        over = (*FLOW, f"particles.seed={seed}")
        with h5py.File(lammps_run(PAPER, tmp_path / f"l{seed}", *over)) as l, \
                h5py.File(vanedem_run(PAPER, tmp_path / f"v{seed}.h5", *over)) as v:
            # vanedem's probe_sum_N counts the pulling contacts (N <= 0, T = 0) too, unless it also
            # writes probe_sum_N_all (issue 13): compare the same sums
            pressing = "probe_sum_N_all" in v["series"]
            mu_v, se_v = mu_and_error(v, True)
            mu_l, se_l = mu_and_error(l, pressing)
            diffs.append(mu_l - mu_v)
            errors.append(math.hypot(se_v, se_l))
            print(f"seed {seed}: vanedem {mu_v:.4f} ± {se_v:.4f}, LAMMPS {mu_l:.4f} ± {se_l:.4f}")
    d = np.array(diffs)
    se = max(d.std(ddof=1) / math.sqrt(len(d)), math.sqrt((np.array(errors) ** 2).sum()) / len(d))
    print(f"difference {d.mean():+.4f} ± {se:.4f}")
    assert abs(d.mean()) <= 2.5 * se
    assert abs(d.mean()) < 0.02


@needs_lammps
def test_the_coulomb_rule_of_a_pulling_contact_is_what_separates_the_flows(tmp_path):
    """Where the dashpot pulls at the end of a collision (N < 0), SPEC sets T = 0 and LAMMPS caps
    |T| at mu |N|. At mu = 0.8 with the rotations blocked the flow along the vane depends on it
    most. Over 20 000 steps (before the flow's chaos has spread the runs far), the mean vane-frame
    x of the beads runs ahead of LAMMPS' in vanedem under SPEC's rule, by about 2 mm; with LAMMPS'
    rule (contact.friction_when_pulling) most of that goes: on three packings the mean lead falls
    to less than 40 % of SPEC's rule's. (Measured: +2.3 mm and +0.65 mm on packing 1; the
    frictionless flow, where the rule plays no part, differs by 0.1 mm; bench/'s deck on its
    packings 1-3: +1.5 to +1.7 mm against -0.06 to +0.43 mm.)"""
    steps = 20000
    lead = {"false": [], "true": []}
    for seed in (1, 2, 3):
        over = ("contact.mu_wall=0.8", "run.rotations=false", f"run.duration={steps * DT!r}",
                "output.snapshot_interval=0", f"particles.seed={seed}")
        with h5py.File(lammps_run(PAPER, tmp_path / f"lmp{seed}", *over)) as f:
            x_lammps, t_lammps = f["series/x_mean"][-1], f["series/time"][-1]
        for rule in lead:
            with h5py.File(vanedem_run(PAPER, tmp_path / f"v{seed}_{rule}.h5", *over,
                                       f"contact.friction_when_pulling={rule}")) as f:
                assert f["series/time"][-1] == pytest.approx(t_lammps, rel=1e-9)
                lead[rule].append(f["series/x_mean"][-1] - x_lammps)
        print(f"packing {seed}: vanedem's mean x - LAMMPS' at step {steps}: SPEC's rule "
              f"{lead['false'][-1] * 1e3:+.3f} mm, LAMMPS' rule {lead['true'][-1] * 1e3:+.3f} mm")
    spec, same = np.mean(lead["false"]), np.mean(lead["true"])
    assert spec > 1e-3
    assert abs(same) < 0.4 * spec


# ------------------------------------------------------------------ tools/lammps-run (make figures ENGINE=lammps)
LAMMPS_RUN_TOOL = REPO / "tools" / "lammps-run"


def run_tool(out, experiment, *overrides, launches, env=()):
    """tools/lammps-run OUT.h5 EXPERIMENT [--set ...] with a launcher that counts its launches in
    the file `launches`: its output, and how many times LAMMPS has been launched so far."""
    launch = launches.with_suffix(".sh")
    if not launch.exists():
        launch.write_text(f"#!/bin/sh\necho launched >> '{launches}'\nexec {shlex.join(launcher())} \"$@\"\n")
        launch.chmod(0o755)
    if not ENGINE.exists():
        pytest.skip(f"{ENGINE} is not built (make engine)")
    r = subprocess.run([str(LAMMPS_RUN_TOOL), str(out), str(experiment), *sets(overrides)], cwd=REPO,
                       capture_output=True, text=True, timeout=600,
                       env={**os.environ, "VANEDEM": str(ENGINE), "LAMMPS_RUN": str(launch), **dict(env)})
    assert r.returncode == 0, r.stdout + r.stderr
    return r.stdout, (len(launches.read_text().splitlines()) if launches.exists() else 0)


def run_file_data(path):
    """Every dataset of a run file, by name (the engine attribute and provenance left out)."""
    data = {}
    with h5py.File(path) as f:
        f.visititems(lambda name, obj: data.__setitem__(name, obj[()]) if isinstance(obj, h5py.Dataset) else None)
    return data


@needs_lammps
def test_lammps_run_makes_a_run_once_and_imports_it_again_after_the_engine_changes(tmp_path):
    """A LAMMPS run is the expensive part of `make figures ENGINE=lammps` (hours here, days on a
    cluster). A rebuilt vanedem remakes every run's target, so tools/lammps-run must import a
    finished run of the same LAMMPS input again instead of launching LAMMPS: the input is the
    same when the deck, data file and parameters are, whatever the comments say (vanedem's
    version, the date, the experiment's comments). A different parameter, an unfinished run, lost
    dumps (LAMMPS_KEEP_DUMPS=0 removes them) or LAMMPS_RERUN=1 launch it again."""
    experiment = tmp_path / "small.toml"
    text = (f'extends = "{PAPER}"\n[particles]\ncount = 60\n[run]\nmax_duration = 0.004\n'
            '[output]\nsnapshot_interval = 0.001\n')
    experiment.write_text(text)
    out, launches = tmp_path / "run.h5", tmp_path / "launches"
    directory = tmp_path / "run.lammps"

    _, n = run_tool(out, experiment, launches=launches)
    assert n == 1
    first = run_file_data(out)
    assert first["snapshots/position"].shape[0] == 5  # t = 0, 1, 2, 3, 4 ms
    kept = sorted(p.name for p in directory.iterdir() if ".dump" in p.name)
    assert kept == ["exits.dump.gz", "flight.dump.gz", "probe.dump.gz", "probe_final.dump.gz",
                    "snapshots.dump.gz"]

    # The same input again (as after a rebuilt engine), and with only a comment added: imported again.
    experiment.write_text("# a comment the run does not depend on\n" + text)
    said, n = run_tool(out, experiment, launches=launches)
    assert n == 1 and "importing it again" in said
    again = run_file_data(out)
    assert again.keys() == first.keys()
    for name in first:
        np.testing.assert_array_equal(again[name], first[name], err_msg=name)
    assert sorted(p.name for p in directory.iterdir() if ".dump" in p.name) == kept
    assert not list(tmp_path.glob("run.lammps.export.*"))  # the fresh export is not left behind

    # A parameter changed: run again.
    _, n = run_tool(out, experiment, "contact.mu_wall=0.5", launches=launches)
    assert n == 2
    assert not np.array_equal(run_file_data(out)["series/x_mean"], first["series/x_mean"])
    # Asked to: run again, though nothing changed.
    _, n = run_tool(out, experiment, "contact.mu_wall=0.5", launches=launches, env={"LAMMPS_RERUN": "1"})
    assert n == 3
    # An unfinished run (LAMMPS stopped before its end) and a run whose dumps are gone: run again.
    log = directory / "log.lammps"
    log.write_text("".join(l for l in log.read_text().splitlines(keepends=True)
                           if not l.startswith("Total wall time")))
    _, n = run_tool(out, experiment, "contact.mu_wall=0.5", launches=launches)
    assert n == 4
    (directory / "probe.dump.gz").unlink()
    _, n = run_tool(out, experiment, "contact.mu_wall=0.5", launches=launches)
    assert n == 5
    _, n = run_tool(out, experiment, "contact.mu_wall=0.5", launches=launches)
    assert n == 5
    # Told to remove the dumps: none left, and the next time LAMMPS runs again.
    _, n = run_tool(out, experiment, "contact.mu_wall=0.5", launches=launches, env={"LAMMPS_KEEP_DUMPS": "0"})
    assert n == 5 and not [p for p in directory.iterdir() if ".dump" in p.name]
    _, n = run_tool(out, experiment, "contact.mu_wall=0.5", launches=launches)
    assert n == 6


def test_lammps_run_names_a_missing_launcher_and_how_to_install_lammps(tmp_path):
    """Without LAMMPS (or with a mistyped launcher) the run fails at once, in one line that names
    the command and how to install it, before anything is exported."""
    r = subprocess.run([str(LAMMPS_RUN_TOOL), str(tmp_path / "run.h5"), str(PAPER)], cwd=REPO,
                       capture_output=True, text=True,
                       env={**os.environ, "VANEDEM": str(ENGINE), "LAMMPS_RUN": "no-such-lmp -np 2"})
    assert r.returncode == 1
    assert r.stderr.count("\n") == 1 and "'no-such-lmp' not found" in r.stderr
    assert "tools/install-deps --lammps" in r.stderr
    assert not list(tmp_path.iterdir())
