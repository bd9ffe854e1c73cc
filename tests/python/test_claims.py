"""The paper's claims C1-C10 (SPEC §6) checked on a reduced sweep, and the single-bead theory.

The reduced sweep takes fewer points of the same experiment files (same physics, same run ids),
so runs already made by `make figures` are reused from build/runs/ and the ones made here serve
the figures too. A run is (re)made when its file is missing or older than the engine or its
experiment files. About 46 runs: some 3-5 minutes on 2 cores when none exists (the 10 of fig03
take 33 s of one core).

The tolerance of each statement and the sentence of the paper it comes from are written beside
it in figures/claims.py. A claim the model does not reproduce is an expected failure (strict)
with the numbers measured here; it is never deleted.
"""
import math
import os
import subprocess
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from conftest import REPO

import claims
import sweeps
import vanedem_data as vd

ENGINE = REPO / sweeps.ENGINE
if not ENGINE.exists():
    pytest.skip(f"{ENGINE} is not built (`make engine`): the claim checks need the engine",
                allow_module_level=True)

# experiment -> sweep key -> the values kept (each a value of the experiment's own [sweep])
REDUCED = {
    "fig08": {"contact.mu_wall": [0.1, 0.2, 0.4, 0.8], "run.rotations": [True, False],
              "particles.seed": [1, 2]},
    "fig10": {"contact.kt": [7500.0, 75000.0], "particles.seed": [1, 2, 3]},  # t(2 dof) = 4.3
    "fig12": {"contact.mu_wall": [0.1, 0.4, 0.8], "vane.rpm": [500, 700],
              "run.rotations": [True, False]},
    # all 5 packings: one packing alone is too noisy to compare 500 and 700 rpm (the quotient
    # of its gradient ratios at 700 and 500 rpm spans 0.5-1.6 over the packings and choices)
    "fig03": {"vane.rpm": [500, 700], "particles.seed": [1, 2, 3, 4, 5]},
    "fig06": {"contact.mu_wall": [0.1, 0.8]},
}


def reduced_runs(experiment):
    full = sweeps.sweep_table(experiment)
    reduced = REDUCED[experiment]
    for key, values in reduced.items():
        assert key in full and all(v in full[key] for v in values), (experiment, key)
    table = {key: reduced.get(key, values) for key, values in full.items()}
    return sweeps.expand(experiment, table)


def make_run(run):
    path = REPO / run.path
    if sweeps.up_to_date(run.path):
        return
    path.parent.mkdir(parents=True, exist_ok=True)
    result = subprocess.run(run.command(engine=str(ENGINE)), cwd=REPO, capture_output=True,
                            text=True)
    assert result.returncode == 0, f"{run.name}: {result.stderr.strip()}"


@pytest.fixture(scope="module")
def runs():
    todo = [run for experiment in REDUCED for run in reduced_runs(experiment)]
    workers = int(os.environ.get("VANEDEM_JOBS", os.cpu_count() or 2))
    with ThreadPoolExecutor(max_workers=workers) as pool:
        list(pool.map(make_run, todo))
    return {exp: [(r, vd.RunData(REPO / r.path)) for r in reduced_runs(exp)] for exp in REDUCED}


def explain(verdict):
    lines = [f"{verdict.claim}: {verdict.text}"]
    lines += [f"  {'ok  ' if ok else 'FAIL'} {part}" for part, ok in verdict.parts.items()]
    lines += [f"  {name} = {value}" for name, value in claims.rows(verdict.numbers)]
    return "\n".join(lines)


def free(runs_):
    return [rd for rd in runs_ if rd[0].value("run.rotations") is True]


@pytest.mark.xfail(strict=True, reason=(
    "C1 not reproduced: the knee is there (slope 0.95 up to μ* ≈ 0.27 on the full sweep, 3 "
    "packings) but μeff = Σ|T|/ΣN over the pressing contacts does not saturate: slope 0.36 above "
    "μ*, μeff ≈ 0.31 at μ = 0.4 and 0.45 at μ = 0.8. The net friction |ΣT|/ΣN levels off (0.26 "
    "at μ = 0.4, 0.29 at 0.8; test_net_friction_saturates): the tangential springs of the stuck contacts of "
    "rolling beads ring, so the magnitudes add while the net force saturates (see "
    "figures/out/REPORT.md)."))
def test_c1_friction_follows_mu_then_saturates(runs):
    v = claims.check_c1(runs["fig08"])
    assert v.holds, explain(v)


def test_net_friction_saturates(runs):
    """C1 read on the net force, not SPEC's Eq. 7 (C1 above stays its strict xfail): the net
    friction |Σ_t ΣT⃗| / Σ_t ΣN of the free-rotation runs, fitted like C1 (continuous two-segment
    line over the reduced fig. 8 sweep, μ = 0.1, 0.2, 0.4, 0.8 × 2 packings), saturates."""
    lacking = [run.name for run, data in runs["fig08"] if not vd.has_net_friction(data)]
    assert not lacking, f"run files without probe_sum_Tx/Tz (older engine): {lacking}"
    v = claims.check_net_saturation(runs["fig08"])
    n = v.numbers
    # "a saturation of the effective friction coefficient" (§4): above μ* the slope is at most
    # 0.3 of the slope below (measured here: about 0.07).
    assert n.slope_above <= 0.3 * n.slope_below, explain(v)
    # "towards a value here around 0.3" (§4): the fitted level at the knee in [0.25, 0.35]
    # (measured here: about 0.253, on the full sweep 0.249; 0.29 at μ = 0.8).
    assert 0.25 <= n.plateau <= 0.35, explain(v)
    # "around μ* ≈ 0.25" (§4): the knee within 0.25 ± 0.1, as for C1 (measured: about 0.26).
    assert abs(n.knee - 0.25) <= 0.1, explain(v)
    assert v.holds, explain(v)   # the same statements, as figures/claims.py writes them


def test_c2_blocked_rotations_follow_mu(runs):
    v = claims.check_c2(runs["fig08"])
    assert v.holds, explain(v)


def test_c3_fluctuations_grow_above_mu_02(runs):
    v = claims.check_c3(free(runs["fig08"]))
    assert v.holds, explain(v)


@pytest.mark.xfail(strict=True, reason=(
    "C4 in part: Rs falls with μ (0.88 at μ = 0.05 to 0.026 at μ = 0.8), but μeff at Rs → 0 "
    "is 0.45, not 0.33: μeff = Σ|T|/ΣN keeps growing with μ (same reading as C1; the net "
    "friction |ΣT|/ΣN there is 0.29)."))
def test_c4_sliding_ratio_falls_and_friction_saturates(runs):
    v = claims.check_c4(free(runs["fig08"]))
    assert v.holds, explain(v)


def test_c5_saturated_friction_depends_on_kt(runs):
    v = claims.check_c5(runs["fig10"])
    assert v.holds, explain(v)


@pytest.mark.xfail(strict=True, reason=(
    "C6 in part: the share differs along the vane (76-80 % in the first bin, 87-95 % in the "
    "second, ~100 % beyond) but does not drop with μ (μ' = 0.4, 500 rpm: ratio largest/smallest "
    "μ 0.98-1.05 in every bin): beads rolling side by side spin the same way, so their mutual "
    "contact slides whatever μ, and rolling at larger μ makes more such contacts."))
def test_c6_sliding_contacts_drop_and_differ_along_the_vane(runs):
    chosen = [rd for rd in free(runs["fig12"]) if rd[0].value("vane.rpm") == 500]
    v = claims.check_c6(chosen)
    assert v.holds, explain(v)


def test_c7_dissipation_saturates_independently_of_omega(runs):
    v = claims.check_c7(runs["fig12"])
    assert v.holds, explain(v)


def fig03_at(runs_, rpm):
    return [rd for rd in runs_ if rd[0].value("vane.rpm") == rpm]


@pytest.mark.xfail(strict=True, reason=(
    "C8 not reproduced at any of the 20 choices of the method (windows ±1.5-2.5 R, signed I or "
    "|I|, with or without t = 0; 500 rpm, 5 packings): I decreases in every layer at one only "
    "(±1.75 R windows, |I|; y = 3 R decreases at 1 of 20); the late I (median over the layers) "
    "is 0.024-0.043, within a factor 3 of 0.01 at 4 choices, and both statements hold together "
    "at none. The wall layer y = R stays ≈ 0.05 (test_wall_inertial_number_stays_near_005): its "
    "shear rate stays a fixed fraction of Ω while Vx(h − y) changes little as the flow thins."))
def test_c8_inertial_number_decreases_to_001(runs):
    v = claims.check_c8(fig03_at(runs["fig03"], 500))
    assert v.holds, explain(v)


def test_wall_inertial_number_stays_near_005(runs):
    """Beside C8, whatever the method's choice: I in the wall layer (y = R, 500 rpm, 5 packings)
    stays ≈ 0.05 (0.05 × 2^±1) in the first and the last third of its record, within the noise
    of the packings (a bootstrap over them)."""
    v = claims.check_wall_inertial_number(fig03_at(runs["fig03"], 500))
    assert len(v.numbers.intervals) == 20, explain(v)
    assert v.holds, explain(v)


@pytest.mark.xfail(strict=True, reason=(
    "C9 not reproduced as a statement of the flow (18 choices of the method: ∂Vx/∂y averaged "
    "over the layer windows ±1.5-2.5 R or one plane over the depth; whole record with or without "
    "t = 0, or Ωt ∈ [1, 2); 5 packings): (∂Vx/∂x)/(∂Vx/∂y) is 2.42-5.11 at 500 rpm and "
    "2.55-6.76 at 700 rpm (2.4-2.6 with the figure's ±2 R windows), above 5 at 700 rpm at the 2 "
    "mid-passage choices only (±2.5 R windows 5.92, one plane 6.76; 4.35 and 5.11 at 500 rpm). "
    "At every choice the 700/500 ratio is 1 within the noise of the packings "
    "(test_gradient_ratio_does_not_grow_with_omega): both rates scale with Ω (∂Vx/∂x ≈ "
    "0.86-0.92 Ω, close to λΩ = 0.905 Ω for μ = 0.1), so no rotation rate separates the flows."))
def test_c9_traction_over_shear_above_5_beyond_600_rpm(runs):
    v = claims.check_c9(runs["fig03"])
    assert v.holds, explain(v)


def test_gradient_ratio_does_not_grow_with_omega(runs):
    """Beside C9, whatever the method's choice: the ratio at 700 rpm is not larger than at
    500 rpm beyond the noise of the 5 packings (a bootstrap over them: every 95 % interval of the
    700/500 ratio reaches 1)."""
    v = claims.check_ratio_flat_in_omega(runs["fig03"])
    assert v.numbers.rpms == (500, 700), explain(v)
    growth = v.numbers.growth
    assert len(growth) == 18, explain(v)
    assert v.holds, explain(v)


def test_c10_layer_changing_beads_spin_opposite(runs):
    v = claims.check_c10(runs["fig06"])
    assert v.holds, explain(v)


def test_mu_eff_mean_attribute_matches_the_series(runs):
    """The engine's mu_eff_mean (Σ_steps Σ|T| / Σ_steps ΣN) and net_friction_mean, and the
    series' interval means weighted by the steps of their rows (vd.row_steps, the last row
    partial), which the μeff(t) of fig. 5 is made of, agree to round-off; the net friction is at
    most μeff."""
    for run, data in runs["fig08"]:
        s, w = data.series, vd.row_steps(data)
        assert vd.mu_eff(s["probe_sum_T"], s["probe_sum_N"], w) == pytest.approx(
            data["mu_eff_mean"], rel=1e-9), run.name
        assert vd.net_friction(s["probe_sum_Tx"], s["probe_sum_Tz"], s["probe_sum_N"], w) == \
            pytest.approx(data["net_friction_mean"], rel=1e-9), run.name
        assert vd.run_net_friction(data) <= vd.run_mu_eff(data) * (1 + 1e-12), run.name


def test_sliding_ratio_from_snapshots_matches_the_engine(runs):
    """Rs recomputed from the snapshots (Eq. 8 with Rθ̇ = −R(ω_z − Ω), beads touching the vane in
    the probe) agrees with the engine's per-step mean: checks the sign convention of the
    contract (with the opposite sign a rolling bead would give Rs ≈ 2, not 0)."""
    for run, data in runs["fig06"]:
        s, R, omega = data.snapshots, data.radius, data.omega
        ratios = []
        for k in range(len(s["time"])):
            pos, vel, wz = s["position"][k], s["velocity"][k], s["spin"][k, :, 2]
            in_probe = ((s["on_vane"][k] == 1)
                        & (np.abs(pos[:, 0] - data["probe.x_center"]) <= data["probe.half_width"])
                        & (pos[:, 2] >= data["probe.z_min"]) & (pos[:, 2] <= data["probe.z_max"])
                        & (np.abs(vel[:, 0]) >= 1e-3))
            slip = vel[in_probe, 0] + R * (wz[in_probe] - omega)
            ratios.extend(np.abs(slip) / np.abs(vel[in_probe, 0]))
        assert len(ratios) > 100, run.name
        assert np.mean(ratios) == pytest.approx(data["sliding_ratio_mean"], abs=0.02), run.name


# --------------------------------------------------------------- single bead (SPEC §6, refs 6-8)

R = 0.003


def single_bead(tmp_path, mu, rotations=True):
    """One bead co-rotating with the vane at x = 5 R, touching it, no gravity; the probe covers
    the whole vane. Returns the run data."""
    omega = 500 * 2 * math.pi / 60
    x0, y0 = 5 * R, R
    csv = tmp_path / "bead.csv"
    csv.write_text("x,y,z,vx,vy,vz,wx,wy,wz\n"
                   f"{x0!r},{y0!r},0,{-omega * y0!r},{omega * x0!r},0,0,0,{omega!r}\n")
    out = tmp_path / "bead.h5"
    sets = {"particles.file": f'"{csv}"', "gravity.g": "[0,0,0]", "contact.mu_wall": repr(mu),
            "run.rotations": "true" if rotations else "false", "vane.rpm": "500",
            "probe.x_center": "0.5", "probe.half_width": "0.495", "probe.z_min": "-0.01",
            "probe.z_max": "0.01", "output.snapshot_interval": "0"}
    args = [str(ENGINE), "run", str(REPO / "experiments" / "paper.toml")]
    for key, value in sets.items():
        args += ["--set", f"{key}={value}"]
    result = subprocess.run(args + ["-o", str(out), "--quiet"], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    return vd.RunData(out)


def growth_rate(data, window):
    """λ of x ∝ e^{λΩt} from a least-squares fit of the linear bead law ẍ = a x + b ẋ + c
    (derivatives in θ = Ωt) over the window; λ is the positive root of λ² − bλ − a = 0.
    The constant c takes up the centrifugal push mΩ²R off the vane (N = 2mΩẋ − mΩ²R for a bead
    centred at y = R), which shifts x by a constant while sliding."""
    theta, x = data.series["theta"], data.series["x_mean"]
    d1 = np.gradient(x, theta)
    d2 = np.gradient(d1, theta)
    m = (theta > window[0]) & (theta < window[1])
    design = np.column_stack([x[m], d1[m], np.ones(m.sum())])
    (a, b, _), *_ = np.linalg.lstsq(design, d2[m], rcond=None)
    return (b + math.sqrt(b * b + 4 * a)) / 2


@pytest.mark.parametrize("mu, rotations", [(0.1, True), (0.5, False)])
def test_single_bead_sliding_grows_as_theory(tmp_path, mu, rotations):
    # Sliding bead: ẍ = Ω² x − 2 μ Ω ẋ, so λ = √(1 + μ²) − μ (SPEC §6, refs 6-8); μ = 0.1 is
    # below the rolling threshold, μ = 0.5 with rotations blocked can only slide.
    data = single_bead(tmp_path, mu, rotations)
    assert growth_rate(data, (1.0, 4.0)) == pytest.approx(math.sqrt(1 + mu**2) - mu, rel=0.01)


def test_single_bead_rolls_above_threshold(tmp_path):
    # Rolling without sliding: (1 + 2/5) ẍ = Ω² x, λ = √(5/7); reached for μ > 1/(7√(5/7));
    # then T/N = (2/7 m Ω² x)/(2 m Ω ẋ − m Ω² R) → 1/(7λ) ≈ 0.169 (SPEC §6) as x grows; read
    # late (θ > 4, x > 70 R), where the correction R/(2λx) is under 1 %.
    mu = 0.5
    assert mu > 1 / (7 * math.sqrt(5 / 7))
    data = single_bead(tmp_path, mu)
    lam = math.sqrt(5 / 7)
    assert growth_rate(data, (1.5, 4.5)) == pytest.approx(lam, rel=0.01)
    m = (data.series["theta"] > 4.0) & (data.series["theta"] < 5.5)
    ratio = vd.mu_eff(data.series["probe_sum_T"][m], data.series["probe_sum_N"][m])
    assert ratio == pytest.approx(1 / (7 * lam), rel=0.02)
