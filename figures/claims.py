"""The paper's claims C1-C10 (SPEC §6) measured on runs: numbers and a verdict.

Each check takes (Run, RunData) pairs and returns a Verdict. The tolerances are the paper's words
turned into numbers; each is written beside its check with the sentence it comes from. The same
checks judge the full sweeps in the report and the reduced sweep of tests/python/test_claims.py.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

import coarse_graining as cg
import stats
import vanedem_data as vd

TEXT = {
    "C1": "μeff ≈ μ (slope ≈ 1) below μ*; above μ* ≈ 0.25 it saturates near 0.3 [§4, fig. 8]",
    "C2": "With rotations blocked, μeff stays ≈ μ over the whole range [§4, fig. 8]",
    "C3": "μeff(t) fluctuates weakly for μ ≤ 0.2, strongly (up to ~30 %) above [§4, fig. 5]",
    "C4": "Rs falls as μ rises; μeff saturates (≈ 0.33) as Rs → 0 [§4, fig. 9]",
    "C5": "The saturated μeff depends on Kt [§4, fig. 10]",
    "C6": "The share of sliding contacts drops sharply above a critical μ, and differs along "
          "the vane [§5, fig. 11]",
    "C7": "Ef + Er saturates above the critical μ at a level independent of Ω; with rotations "
          "blocked Ef keeps growing and ends above the free-rotation value [§6, fig. 12]",
    "C8": "I decreases in time and tends to ≈ 0.01 [§3.2, fig. 3]",
    "C9": "For Ω above 600 rpm, (∂Vx/∂x)/(∂Vx/∂y) > 5 [§3.2]",
    "C10": "At high μ, beads changing layer spin opposite (Rθ̇ > 0) to those of the first "
           "layer (Rθ̇ < 0) [§4, fig. 6]",
    # not a claim of SPEC §6: C1 read on the net force (check_net_saturation)
    "net": "The net friction |ΣT⃗|/ΣN follows μ below μ* and saturates near 0.3 above it "
           "(C1 read on the vector sum of the tangential forces, not SPEC's Eq. 7)",
}


@dataclass
class Verdict:
    claim: str
    holds: bool
    numbers: dict = field(default_factory=dict)   # name -> value (floats, or text)
    parts: dict = field(default_factory=dict)     # sub-statement -> bool

    @property
    def text(self) -> str:
        return TEXT[self.claim]


def _pick(runs, **where):
    """Runs whose overrides have the given values (keys with '.' written as '__')."""
    out = []
    for run, data in runs:
        values = dict(run.overrides)
        if all(values.get(k.replace("__", ".")) == v for k, v in where.items()):
            out.append((run, data))
    return out


def _means(runs, key, measure):
    groups = vd.ensemble(runs, [key], measure)
    x = np.array([k[0] for k in groups], dtype=float)
    stat = np.array([stats.mean_ci(v)[:2] for v in groups.values()])
    return x, stat[:, 0], stat[:, 1], groups


# ------------------------------------------------------------------------- C1, C2 (fig. 8)

def friction_knee(runs, bootstrap: int = 400, measure=vd.run_mu_eff):
    """Piecewise-linear fit of a run measure (μeff by default) against μ over the free-rotation
    ensemble, with bootstrap 95 % intervals of the knee μ*, the plateau, the two slopes and
    their ratio."""
    free = [(r, d) for r, d in runs if r.value("run.rotations") is True]
    x = np.array([r.value("contact.mu_wall") for r, _ in free], dtype=float)
    y = np.array([measure(d) for _, d in free])
    fit = stats.knee_fit(x, y)
    boot = stats.bootstrap_knee(x, y, samples=bootstrap)
    ci = {name: stats.interval([getattr(b, name) for b in boot])
          for name in ("knee", "plateau", "slope_below", "slope_above")}
    ci["slope_ratio"] = stats.interval([b.slope_above / b.slope_below for b in boot])
    return fit, ci


def check_c1(runs) -> Verdict:
    fit, ci = friction_knee(runs)
    parts = {
        # "The slope of the curve is equal to 1" (§4): slope 1 ± 0.15 below μ*.
        "slope below μ* within 1 ± 0.15": abs(fit.slope_below - 1) <= 0.15,
        # "a saturation of the effective friction coefficient" (§4): slope above μ* under 0.2.
        "slope above μ* below 0.2 (saturation)": abs(fit.slope_above) <= 0.2,
        # "around μ* ≈ 0.25" (§4): knee within 0.25 ± 0.1.
        "μ* within 0.25 ± 0.1": abs(fit.knee - 0.25) <= 0.1,
        # "towards a value here around 0.3" (§4): μeff at the knee within 0.3 ± 0.06 (20 %).
        "μeff at the knee within 0.3 ± 0.06": abs(fit.plateau - 0.3) <= 0.06,
    }
    numbers = {"μ*": fit.knee, "μ* 95 % CI": ci["knee"], "μeff at the knee": fit.plateau,
               "μeff at the knee 95 % CI": ci["plateau"], "slope below μ*": fit.slope_below,
               "slope below 95 % CI": ci["slope_below"], "slope above μ*": fit.slope_above,
               "slope above 95 % CI": ci["slope_above"], "fit rms": fit.rms}
    mu, mean, half, _ = _means([rd for rd in runs if rd[0].value("run.rotations") is True],
                               "contact.mu_wall", vd.run_mu_eff)
    numbers["μeff (free) per μ"] = {float(m): (float(a), float(b)) for m, a, b in zip(mu, mean, half)}
    return Verdict("C1", all(parts.values()), numbers, parts)


def check_c2(runs) -> Verdict:
    blocked = [(r, d) for r, d in runs if r.value("run.rotations") is False]
    mu, mean, half, _ = _means(blocked, "contact.mu_wall", vd.run_mu_eff)
    deviation = np.abs(mean / mu - 1)
    # "remains equal to the microscopic friction coefficient" (§4): within 10 % at every μ.
    parts = {"|μeff/μ − 1| ≤ 0.1 at every μ": bool(np.all(deviation <= 0.1))}
    numbers = {"max |μeff/μ − 1|": float(deviation.max()),
               "at μ": float(mu[np.argmax(deviation)]),
               "μeff (blocked) per μ": {float(m): (float(a), float(b))
                                        for m, a, b in zip(mu, mean, half)}}
    return Verdict("C2", all(parts.values()), numbers, parts)


def _per_mu(runs, measure):
    mu, mean, half, _ = _means(runs, "contact.mu_wall", measure)
    return {float(m): (float(a), float(b)) for m, a, b in zip(mu, mean, half)}


def net_ratio(data) -> float:
    """|ΣT⃗| / Σ|T| of a run (1 when every tangential force points the same way)."""
    return vd.run_net_friction(data) / vd.run_mu_eff(data)


def check_net_saturation(runs) -> Verdict:
    """C1 read on the net force: the same knee fit as check_c1 on |Σ_t ΣT⃗| / Σ_t ΣN of the
    free-rotation runs. Raises vd.MissingSeries when a run file lacks the vector sum of T."""
    fit, ci = friction_knee(runs, measure=vd.run_net_friction)
    ratio = fit.slope_above / fit.slope_below
    parts = {
        # "a saturation of the effective friction coefficient" (§4): above μ* the slope is at
        # most 0.3 of the slope below (a ratio rather than C1's absolute 0.2, since the net
        # friction's slope below is itself under 1).
        "slope above μ* ≤ 0.3 × slope below (saturation)": ratio <= 0.3,
        # "towards a value here around 0.3" (§4): net friction at the knee in [0.25, 0.35].
        "net friction at the knee within 0.3 ± 0.05": abs(fit.plateau - 0.3) <= 0.05,
        # "around μ* ≈ 0.25" (§4): the knee within 0.25 ± 0.1, as in C1.
        "μ* within 0.25 ± 0.1": abs(fit.knee - 0.25) <= 0.1,
    }
    free = [rd for rd in runs if rd[0].value("run.rotations") is True]
    blocked = [rd for rd in runs if rd[0].value("run.rotations") is False]
    numbers = {"μ*": fit.knee, "μ* 95 % CI": ci["knee"], "net friction at the knee": fit.plateau,
               "net friction at the knee 95 % CI": ci["plateau"],
               "slope below μ*": fit.slope_below, "slope below 95 % CI": ci["slope_below"],
               "slope above μ*": fit.slope_above, "slope above 95 % CI": ci["slope_above"],
               "slope above / slope below": ratio, "slope ratio 95 % CI": ci["slope_ratio"],
               "fit rms": fit.rms,
               "net friction (free) per μ": _per_mu(free, vd.run_net_friction),
               "|ΣT⃗|/Σ|T| (free) per μ": _per_mu(free, net_ratio)}
    if blocked:
        numbers["|ΣT⃗|/Σ|T| (blocked) per μ"] = _per_mu(blocked, net_ratio)
    return Verdict("net", all(parts.values()), numbers, parts)


# ------------------------------------------------------------------------------ C3 (fig. 5)

def fluctuations(runs):
    """Relative fluctuations of μeff(t) (1 ms blocks, populated probe) per μ, averaged over the
    packings: dict μ -> (σ/mean, max |μ − mean|/mean, fast σ/mean)."""
    free = [(r, d) for r, d in runs if r.value("run.rotations") is True]
    out = {}
    for mu, values in vd.ensemble(free, ["contact.mu_wall"],
                                  lambda d: vd.relative_fluctuation(*vd.mu_eff_series(d)[1:])).items():
        arr = np.array(values, dtype=float)
        out[float(mu[0])] = tuple(float(np.nanmean(arr[:, i])) for i in range(3))
    return out


def check_c3(runs) -> Verdict:
    fl = fluctuations(runs)
    low = [v for mu, v in fl.items() if mu <= 0.2]
    high = [v for mu, v in fl.items() if mu > 0.2]
    low_std, low_fast = max(v[0] for v in low), max(v[2] for v in low)
    high_max, high_fast = max(v[1] for v in high), max(v[2] for v in high)
    parts = {
        # "These fluctuations are very weak for values of μ smaller or equal to 0.2" (§4).
        "σ/mean ≤ 5 % for every μ ≤ 0.2": low_std <= 0.05,
        # "much more important, as much as 30 % in relative value" (§4): excursions >= 15 %
        # at some μ > 0.2,
        "excursions ≥ 15 % at some μ > 0.2": high_max >= 0.15,
        # and fast fluctuations (not only the slow drift) at least 3 times those at μ <= 0.2.
        "fast σ at some μ > 0.2 ≥ 3 × the largest at μ ≤ 0.2": high_fast >= 3 * low_fast,
    }
    numbers = {"σ/mean, max excursion, fast σ/mean per μ": fl,
               "largest σ/mean at μ ≤ 0.2": low_std, "largest fast σ/mean at μ ≤ 0.2": low_fast,
               "largest excursion at μ > 0.2": high_max,
               "largest fast σ/mean at μ > 0.2": high_fast}
    return Verdict("C3", all(parts.values()), numbers, parts)


# ------------------------------------------------------------------------------ C4 (fig. 9)

def _rank(v):
    return np.argsort(np.argsort(v)).astype(float)


def check_c4(runs) -> Verdict:
    free = [(r, d) for r, d in runs if r.value("run.rotations") is True]
    mu, rs, rs_half, _ = _means(free, "contact.mu_wall", vd.run_sliding_ratio)
    _, mueff, _, _ = _means(free, "contact.mu_wall", vd.run_mu_eff)
    spearman = float(np.corrcoef(_rank(mu), _rank(rs))[0, 1])
    k = int(np.nanargmin(rs))
    parts = {
        # "as μeff increases, the value of the sliding ratio Rs decreases" (§4):
        # rank correlation of Rs with μ at most −0.8.
        "Rs falls with μ (Spearman ρ ≤ −0.8)": spearman <= -0.8,
        # "saturated at a value equal to 0.33 for a sliding ratio equal to 0" (§4):
        # the smallest Rs under 0.1, and μeff there 0.33 ± 0.05.
        "smallest Rs ≤ 0.1": rs[k] <= 0.1,
        "μeff at the smallest Rs within 0.33 ± 0.05": abs(mueff[k] - 0.33) <= 0.05,
    }
    numbers = {"Spearman ρ(μ, Rs)": spearman, "smallest Rs": float(rs[k]),
               "at μ": float(mu[k]), "μeff there": float(mueff[k]),
               "Rs per μ": {float(m): (float(a), float(b)) for m, a, b in zip(mu, rs, rs_half)}}
    return Verdict("C4", all(parts.values()), numbers, parts)


# ----------------------------------------------------------------------------- C5 (fig. 10)

def check_c5(runs) -> Verdict:
    kt, mean, half, groups = _means(runs, "contact.kt", vd.run_mu_eff)
    lo, hi = int(np.argmin(mean)), int(np.argmax(mean))
    spread = float(mean[hi] - mean[lo])
    combined = float(np.sqrt(np.nan_to_num(half[lo]) ** 2 + np.nan_to_num(half[hi]) ** 2))
    parts = {
        # "depends essentially on ... the tangential contact stiffness Kt" (§4): the extreme
        # means differ by more than their combined 95 % half-widths, and by at least 5 %.
        "extreme means differ beyond their 95 % intervals": spread > combined,
        "and by ≥ 5 % of the mean": spread >= 0.05 * float(np.mean(mean)),
    }
    numbers = {"μeff per Kt (N/m)": {float(k): (float(a), float(b))
                                     for k, a, b in zip(kt, mean, half)},
               "spread of the means": spread, "combined 95 % half-width": combined}
    return Verdict("C5", all(parts.values()), numbers, parts)


# ----------------------------------------------------------------------------- C6 (fig. 11)

def check_c6(runs) -> Verdict:
    chosen = sorted(runs, key=lambda rd: rd[0].value("contact.mu_wall"))
    mu = np.array([r.value("contact.mu_wall") for r, _ in chosen], dtype=float)
    share = np.array([vd.sliding_share_per_bin(d) for _, d in chosen])     # [μ, bin]
    bins = [b for b in range(share.shape[1]) if np.all(np.isfinite(share[:, b]))]
    drop_ratio = {b: float(share[-1, b] / share[0, b]) if share[0, b] > 0 else float("nan")
                  for b in bins}
    steps = np.diff(share[:, bins], axis=0)                                  # [μ-1, bin]
    total = share[0, bins] - share[-1, bins]
    sharp = [float(-steps[:, i].min() / total[i]) if total[i] > 0.01 else float("nan")
             for i in range(len(bins))]
    spread = float(np.nanmax(np.nanmax(share[:, bins], axis=1) - np.nanmin(share[:, bins], axis=1)))
    parts = {
        # "a strong decrease in the ratio of sliding contacts ... above a certain critical
        # friction coefficient" (§5): at least halved from the smallest to the largest μ, in
        # every bin, with one step between neighbouring μ carrying half of the drop.
        "share at least halved from smallest to largest μ in every bin":
            bool(bins) and all(v <= 0.5 for v in drop_ratio.values()),
        "one μ step carries ≥ half of the drop (sharp) in every bin":
            bool(bins) and all(s >= 0.5 for s in sharp),   # NaN (no drop) fails
        # "the transition curve is not invariant along the radial direction" (§5): bins differ
        # by at least 5 percentage points at some μ.
        "bins differ by ≥ 5 points at some μ": spread >= 0.05,
    }
    numbers = {"share per μ (bins 0…B−1)": {float(m): [float(v) for v in row]
                                             for m, row in zip(mu, share)},
               "largest/smallest-μ ratio per bin": drop_ratio,
               "share of the drop in one step, per bin": dict(zip(bins, sharp)),
               "largest spread between bins": spread}
    return Verdict("C6", all(parts.values()), numbers, parts)


# ----------------------------------------------------------------------------- C7 (fig. 12)

X_166R = 166.0


def energy_166R(data):
    """(Ef + Er in J, Ef + Er over W, Ef in J) when the beads' mean x reaches 166 R."""
    x = X_166R * data.radius
    ef = vd.value_at_mean_x(data, "E_friction", x)
    er = vd.value_at_mean_x(data, "E_rot", x)
    w = vd.value_at_mean_x(data, "W_vane", x)
    return ef + er, (ef + er) / w, ef


def check_c7(runs, saturated_from: float = 0.4) -> Verdict:
    rpms = sorted({r.value("vane.rpm") for r, _ in runs})
    table, parts = {}, {}
    sat_levels, sat_shares, growth_blocked, blocked_above = [], [], [], []
    flat = []
    for rpm in rpms:
        for free in (True, False):
            sel = sorted([(r, d) for r, d in runs if r.value("vane.rpm") == rpm
                          and r.value("run.rotations") is free],
                         key=lambda rd: rd[0].value("contact.mu_wall"))
            table[(rpm, free)] = {float(r.value("contact.mu_wall")): energy_166R(d) for r, d in sel}
        free_t, blocked_t = table[(rpm, True)], table[(rpm, False)]
        high = [m for m in free_t if m >= saturated_from]
        top = max(free_t)
        sat = np.array([free_t[m][0] for m in high])
        flat.append(float((sat.max() - sat.min()) / sat.mean()))
        sat_levels.append(float(sat.mean()))
        sat_shares.append(float(np.mean([free_t[m][1] for m in high])))
        growth_blocked.append(float(blocked_t[top][2] / blocked_t[min(high)][2]))
        blocked_above.append(bool(blocked_t[top][2] > free_t[top][0]))
    level_spread = float((max(sat_levels) - min(sat_levels)) / np.mean(sat_levels))
    share_spread = float((max(sat_shares) - min(sat_shares)) / np.mean(sat_shares))
    parts = {
        # "a saturation of the sum of the energy from a critical value of the friction
        # coefficient" (§6): for μ >= 0.4 Ef + Er varies by at most 20 % at every Ω.
        f"free: Ef + Er flat within 20 % for μ ≥ {saturated_from:g}": max(flat) <= 0.2,
        # "this saturated value being independent of the rotational velocity" (§6): read on the
        # share of the vane's work W (SPEC §4: comparable between rotation speeds), the levels
        # within 20 % of their mean. In joules every energy scales as Ω², the spread is reported.
        "saturated (Ef + Er)/W independent of Ω within 20 %": share_spread <= 0.2,
        # "Beyond the critical friction coefficient, the frictional energy increases" (§6):
        # blocked Ef grows by >= 10 % from μ = 0.4 to the largest μ, at every Ω,
        "blocked: Ef grows ≥ 10 % above μ* at every Ω": min(growth_blocked) >= 1.1,
        # "reduces the dissipated energy" (§6): blocked Ef above free Ef + Er at the largest μ.
        "blocked Ef above free Ef + Er at the largest μ, every Ω": all(blocked_above),
    }
    numbers = {"relative variation of free Ef + Er for μ ≥ 0.4, per Ω": dict(zip(rpms, flat)),
               "saturated Ef + Er (J) per Ω": dict(zip(rpms, sat_levels)),
               "spread of the saturated level (J) over Ω": level_spread,
               "saturated (Ef + Er)/W per Ω": dict(zip(rpms, sat_shares)),
               "spread of the saturated share over Ω": share_spread,
               "blocked Ef(largest μ)/Ef(0.4) per Ω": dict(zip(rpms, growth_blocked))}
    return Verdict("C7", all(parts.values()), numbers, parts)


# ----------------------------------------------------------------------- C8, C9 (figs 3, 4)

def check_c8(runs) -> Verdict:
    h = cg.ensemble_inertial(runs)
    I = cg.finite_mean(h["I"], axis=0)                     # ensemble mean [K, layers]
    theta = h["theta"][0]
    early, late, spans = [], [], []
    for i in range(I.shape[1]):
        finite = np.nonzero(np.isfinite(I[:, i]))[0]
        third = max(len(finite) // 3, 1)
        early.append(float(np.median(I[finite[:third], i])))
        late.append(float(np.median(I[finite[-third:], i])))
        spans.append((float(theta[finite[0]]), float(theta[finite[-1]])))
    late_level = float(np.median(late))
    parts = {
        # "The inertial number I decreases as a function of time" (§3.2): in every layer, the
        # median over the last third of its record below that over the first third.
        "I decreases in every layer (late median < early median)":
            all(l < e for e, l in zip(early, late)),
        # "converges towards a value around I ≈ 0.01" (§3.2): the late medians (median over the
        # layers) within a factor 3 of 0.01.
        "late I within 0.01 × 3^±1": 0.01 / 3 <= late_level <= 0.03,
    }
    layers = [f"y = {y:g} R" for y in cg.LAYER_Y]
    numbers = {"early I (median, first third) per layer": dict(zip(layers, early)),
               "late I (median, last third) per layer": dict(zip(layers, late)),
               "late I, median over layers": late_level,
               "Ωt span of each layer's record (rad)": dict(zip(layers, spans))}
    return Verdict("C8", all(parts.values()), numbers, parts)


def gradient_ratio(runs):
    """Median over the record of (∂Vx/∂x)/(∂Vx/∂y), both averaged over the ensemble and the
    layers at each snapshot."""
    h = cg.ensemble_inertial(runs)
    with np.errstate(invalid="ignore", divide="ignore"):
        traction = cg.finite_mean(cg.finite_mean(h["dVx_dx"], axis=0), axis=1)
        shear = cg.finite_mean(cg.finite_mean(h["dVx_dy"], axis=0), axis=1)
        ratio = traction / shear
    ok = np.isfinite(ratio)
    return float(np.median(ratio[ok])) if ok.any() else float("nan"), \
        float(np.median(traction[ok])) if ok.any() else float("nan"), \
        float(np.median(shear[ok])) if ok.any() else float("nan")


def check_c9(runs) -> Verdict:
    by_rpm = {}
    for rpm in sorted({r.value("vane.rpm") for r, _ in runs}):
        by_rpm[rpm] = gradient_ratio([rd for rd in runs if rd[0].value("vane.rpm") == rpm])
    fast = {rpm: v for rpm, v in by_rpm.items() if rpm > 600}
    # "for values of Ω over 600 rpm, the ratio of the two gradients is above 5" (§3.2).
    parts = {"(∂Vx/∂x)/(∂Vx/∂y) > 5 at every Ω > 600 rpm":
             bool(fast) and all(v[0] > 5 for v in fast.values())}
    numbers = {"median ratio, ∂Vx/∂x (1/s), ∂Vx/∂y (1/s) per rpm": by_rpm}
    return Verdict("C9", all(parts.values()), numbers, parts)


# ----------------------------------------------------------------------------- C10 (fig. 6)

def check_c10(runs) -> Verdict:
    run, data = max(runs, key=lambda rd: rd[0].value("contact.mu_wall"))
    g = vd.spin_groups(data)
    first, changing = g["first_mean_spin"], g["changing_mean_spin"]
    # "particles changing layers with high friction coefficient have a spin in the opposite
    # direction ... to the spin of the particle in the layer below or near the boundary" (§4).
    # The sign of Rθ̇ depends on a convention the paper leaves open (its Eq. 8 makes a bead
    # rolling outward have Rθ̇ = ẋ > 0); the claim checked is the opposite sign.
    parts = {"opposite signs of the mean Rθ̇ of the two groups": bool(first * changing < 0)}
    numbers = {"μ": float(run.value("contact.mu_wall")),
               "first layer: beads, mean Rθ̇ (m/s)": (int(len(g["first"])), first),
               "changing layer: beads, mean Rθ̇ before arrival (m/s)":
                   (int(len(g["changing"])), changing)}
    return Verdict("C10", all(parts.values()), numbers, parts)
