"""The paper's claims C1-C10 (SPEC §6) measured on runs: numbers and a verdict.

Each check takes (Run, RunData) pairs and returns a Verdict. The tolerances are the paper's words
turned into numbers; each is written beside its check with the sentence it comes from. The same
checks judge the full sweeps in the report and the reduced sweep of tests/python/test_claims.py.
"""
from __future__ import annotations

import math

from dataclasses import dataclass, field, fields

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
    # not claims of SPEC §6: C1 read on the net force (check_net_saturation), and what the
    # model gives beside C8 and C9 whatever the method's choices
    "net": "The net friction |ΣT⃗|/ΣN follows μ below μ* and saturates near 0.3 above it "
           "(C1 read on the vector sum of the tangential forces, not SPEC's Eq. 7)",
    "wall I": "I in the wall layer (y = R) stays ≈ 0.05 through the passage of the flow",
    "ratio-Ω": "(∂Vx/∂x)/(∂Vx/∂y) does not grow with Ω between the two rotation rates",
}


def measured(label: str, default=None):
    """A field of a claim's numbers, with the words the report prints before its value (the
    text is for display only: code reads the field by its name)."""
    return field(default=default, metadata={"label": label})


def rows(numbers) -> list[tuple[str, object]]:
    """(label, value) of every field of a claim's numbers that has a value, in their order."""
    return [(f.metadata["label"], getattr(numbers, f.name)) for f in fields(numbers)
            if getattr(numbers, f.name) is not None]


@dataclass
class Verdict:
    """A check's outcome: whether the claim holds, its sub-statements (display text -> bool)
    and the numbers measured (a dataclass of the check's own, read by field; rows() gives
    them with their labels)."""
    claim: str
    holds: bool
    numbers: object
    parts: dict = field(default_factory=dict)     # sub-statement -> bool

    @property
    def text(self) -> str:
        return TEXT[self.claim]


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


@dataclass
class KneeNumbers:
    """The two-segment fit of a friction against μ (friction_knee), 95 % intervals as (lo, hi)."""
    knee: float = measured("μ*")
    knee_ci: tuple = measured("μ* 95 % CI")
    plateau: float = measured("μeff at the knee")
    plateau_ci: tuple = measured("μeff at the knee 95 % CI")
    slope_below: float = measured("slope below μ*")
    slope_below_ci: tuple = measured("slope below 95 % CI")
    slope_above: float = measured("slope above μ*")
    slope_above_ci: tuple = measured("slope above 95 % CI")
    fit_rms: float = measured("fit rms")


@dataclass
class C1Numbers(KneeNumbers):
    per_mu: dict = measured("μeff (free) per μ")   # μ -> (mean, 95 % half-width)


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
    numbers = C1Numbers(fit.knee, ci["knee"], fit.plateau, ci["plateau"], fit.slope_below,
                        ci["slope_below"], fit.slope_above, ci["slope_above"], fit.rms,
                        _per_mu([rd for rd in runs if rd[0].value("run.rotations") is True],
                                vd.run_mu_eff))
    return Verdict("C1", all(parts.values()), numbers, parts)


@dataclass
class C2Numbers:
    max_deviation: float = measured("max |μeff/μ − 1|")
    at_mu: float = measured("at μ")
    per_mu: dict = measured("μeff (blocked) per μ")   # μ -> (mean, 95 % half-width)


def check_c2(runs) -> Verdict:
    blocked = [(r, d) for r, d in runs if r.value("run.rotations") is False]
    mu, mean, half, _ = _means(blocked, "contact.mu_wall", vd.run_mu_eff)
    deviation = np.abs(mean / mu - 1)
    # "remains equal to the microscopic friction coefficient" (§4): within 10 % at every μ.
    parts = {"|μeff/μ − 1| ≤ 0.1 at every μ": bool(np.all(deviation <= 0.1))}
    numbers = C2Numbers(float(deviation.max()), float(mu[np.argmax(deviation)]),
                        {float(m): (float(a), float(b)) for m, a, b in zip(mu, mean, half)})
    return Verdict("C2", all(parts.values()), numbers, parts)


def _per_mu(runs, measure):
    mu, mean, half, _ = _means(runs, "contact.mu_wall", measure)
    return {float(m): (float(a), float(b)) for m, a, b in zip(mu, mean, half)}


def net_ratio(data) -> float:
    """|ΣT⃗| / Σ|T| of a run (1 when every tangential force points the same way)."""
    return vd.run_net_friction(data) / vd.run_mu_eff(data)


@dataclass
class NetNumbers:
    """The knee fit of check_net_saturation (as KneeNumbers, on the net friction)."""
    knee: float = measured("μ*")
    knee_ci: tuple = measured("μ* 95 % CI")
    plateau: float = measured("net friction at the knee")
    plateau_ci: tuple = measured("net friction at the knee 95 % CI")
    slope_below: float = measured("slope below μ*")
    slope_below_ci: tuple = measured("slope below 95 % CI")
    slope_above: float = measured("slope above μ*")
    slope_above_ci: tuple = measured("slope above 95 % CI")
    slope_ratio: float = measured("slope above / slope below")
    slope_ratio_ci: tuple = measured("slope ratio 95 % CI")
    fit_rms: float = measured("fit rms")
    per_mu: dict = measured("net friction (free) per μ")   # μ -> (mean, 95 % half-width)
    share_free: dict = measured("|ΣT⃗|/Σ|T| (free) per μ")
    share_blocked: dict = measured("|ΣT⃗|/Σ|T| (blocked) per μ")   # None without blocked runs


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
    numbers = NetNumbers(fit.knee, ci["knee"], fit.plateau, ci["plateau"], fit.slope_below,
                         ci["slope_below"], fit.slope_above, ci["slope_above"], ratio,
                         ci["slope_ratio"], fit.rms, _per_mu(free, vd.run_net_friction),
                         _per_mu(free, net_ratio),
                         _per_mu(blocked, net_ratio) if blocked else None)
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


@dataclass
class C3Numbers:
    per_mu: dict = measured("σ/mean, max excursion, fast σ/mean per μ")
    low_std: float = measured("largest σ/mean at μ ≤ 0.2")
    low_fast: float = measured("largest fast σ/mean at μ ≤ 0.2")
    high_max: float = measured("largest excursion at μ > 0.2")
    high_fast: float = measured("largest fast σ/mean at μ > 0.2")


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
    numbers = C3Numbers(per_mu=fl, low_std=low_std, low_fast=low_fast, high_max=high_max,
                        high_fast=high_fast)
    return Verdict("C3", all(parts.values()), numbers, parts)


# ------------------------------------------------------------------------------ C4 (fig. 9)

def _rank(v):
    return np.argsort(np.argsort(v)).astype(float)


@dataclass
class C4Numbers:
    spearman: float = measured("Spearman ρ(μ, Rs)")
    smallest_rs: float = measured("smallest Rs")
    at_mu: float = measured("at μ")
    mu_eff_there: float = measured("μeff there")
    rs_per_mu: dict = measured("Rs per μ")   # μ -> (mean, 95 % half-width)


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
    numbers = C4Numbers(spearman=spearman, smallest_rs=float(rs[k]), at_mu=float(mu[k]),
                        mu_eff_there=float(mueff[k]),
                        rs_per_mu={float(m): (float(a), float(b)) for m, a, b in zip(mu, rs, rs_half)})
    return Verdict("C4", all(parts.values()), numbers, parts)


# ----------------------------------------------------------------------------- C5 (fig. 10)

@dataclass
class C5Numbers:
    per_kt: dict = measured("μeff per Kt (N/m)")   # Kt -> (mean, 95 % half-width)
    spread: float = measured("spread of the means")
    combined_half_width: float = measured("combined 95 % half-width")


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
    numbers = C5Numbers(per_kt={float(k): (float(a), float(b)) for k, a, b in zip(kt, mean, half)},
                        spread=spread, combined_half_width=combined)
    return Verdict("C5", all(parts.values()), numbers, parts)


# ----------------------------------------------------------------------------- C6 (fig. 11)

@dataclass
class C6Numbers:
    share_per_mu: dict = measured("share per μ (bins 0…B−1)")
    drop_ratio: dict = measured("largest/smallest-μ ratio per bin")
    sharpness: dict = measured("share of the drop in one step, per bin")
    spread: float = measured("largest spread between bins")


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
    numbers = C6Numbers(share_per_mu={float(m): [float(v) for v in row] for m, row in zip(mu, share)},
                        drop_ratio=drop_ratio, sharpness=dict(zip(bins, sharp)), spread=spread)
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


@dataclass
class C7Numbers:
    flatness: dict = measured("relative variation of free Ef + Er for μ ≥ 0.4, per Ω")
    levels: dict = measured("saturated Ef + Er (J) per Ω")
    level_spread: float = measured("spread of the saturated level (J) over Ω")
    shares: dict = measured("saturated (Ef + Er)/W per Ω")
    share_spread: float = measured("spread of the saturated share over Ω")
    growth_blocked: dict = measured("blocked Ef(largest μ)/Ef(0.4) per Ω")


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
    numbers = C7Numbers(flatness=dict(zip(rpms, flat)), levels=dict(zip(rpms, sat_levels)),
                        level_spread=level_spread, shares=dict(zip(rpms, sat_shares)),
                        share_spread=share_spread, growth_blocked=dict(zip(rpms, growth_blocked)))
    return Verdict("C7", all(parts.values()), numbers, parts)


# ----------------------------------------------------------------------- C8, C9 (figs 3, 4)
#
# The paper does not say how it estimated the gradients nor which snapshots it read, and the
# numbers depend on it (figures/coarse_graining.py). C8 and C9 are read at every defensible
# choice (cg.inertial_methods, cg.ratio_methods); a statement holds when it holds at all of
# them, and the numbers say which choice gives which. What the model gives whatever the
# choice is checked on its own (check_wall_inertial_number, check_ratio_flat_in_omega).

LAYER_NAMES = [f"y = {y:g} R" for y in cg.LAYER_Y]
WALL_LAYER = cg.LAYER_Y.index(1.0)   # the layer centred at y = R, touching the vane
BOOTSTRAP_RESAMPLES = 400   # resamples of the packings, for the 95 % intervals
NEXT_LAYER = cg.LAYER_Y.index(3.0)   # the layer centred at y = 3 R, on the wall layer


def _span(values) -> tuple[float, float]:
    """(smallest, largest) of the finite values; NaNs when there is none."""
    values = np.array(list(values), dtype=float)
    values = values[np.isfinite(values)]
    if not values.size:
        return float("nan"), float("nan")
    return float(values.min()), float(values.max())


def _median(values) -> float:
    """Median of the finite values; NaN when there is none."""
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    return float(np.median(values)) if values.size else float("nan")


def layer_thirds(runs, method: cg.Method, ensemble=None, packings=None):
    """Per layer, the medians of the ensemble-mean I over the first and the last third of the
    layer's record (its snapshots with a finite I), and the record's Ωt span (rad); NaNs for a
    layer without a record. `ensemble`: cg.ensemble_inertial(runs, method), if made already;
    `packings`: which of its packings to average (a bootstrap resample), all by default."""
    h = ensemble if ensemble is not None else cg.ensemble_inertial(runs, method)
    I = h["I"] if packings is None else h["I"][packings]
    I = cg.finite_mean(I, axis=0)                          # ensemble mean [K, layers]
    theta = h["theta"][0]
    early, late, spans = [], [], []
    for i in range(I.shape[1]):
        finite = np.nonzero(np.isfinite(I[:, i]))[0]
        if not finite.size:
            early.append(float("nan"))
            late.append(float("nan"))
            spans.append((float("nan"), float("nan")))
            continue
        third = max(len(finite) // 3, 1)
        early.append(float(np.median(I[finite[:third], i])))
        late.append(float(np.median(I[finite[-third:], i])))
        spans.append((float(theta[finite[0]]), float(theta[finite[-1]])))
    return early, late, spans


def wall_layer_intervals(runs, method: cg.Method, resamples: int = BOOTSTRAP_RESAMPLES, seed: int = 0):
    """I at y = R over the first and the last third of its record, at `method`, each with its
    95 % bootstrap interval over the packings: ((early, lo, hi), (late, lo, hi))."""
    h = cg.ensemble_inertial(runs, method)
    n = h["I"].shape[0]
    rng = np.random.default_rng(seed)
    boot = np.array([[v[WALL_LAYER] for v in layer_thirds(runs, method, h, rng.integers(0, n, n))[:2]]
                     for _ in range(resamples)])
    point = [v[WALL_LAYER] for v in layer_thirds(runs, method, h)[:2]]
    return tuple((p, float(np.nanpercentile(boot[:, j], 2.5)), float(np.nanpercentile(boot[:, j], 97.5)))
                 for j, p in enumerate(point))


def inertial_table(runs) -> dict:
    """layer_thirds at every choice of cg.inertial_methods(): {Method: (early, late, spans)}."""
    return {m: layer_thirds(runs, m) for m in cg.inertial_methods()}


@dataclass
class C8Numbers:
    choices: int = measured("choices")
    choices_vary: str = measured("choices vary")
    holds_at: list = measured("choices where C8 holds (both statements)")
    decreasing_at: list = measured("choices where I decreases in every layer")
    decreasing_per_layer: dict = measured("choices where I decreases, per layer (signed I, |I|)")
    near_at: list = measured("choices where late I is within 0.01 × 3^±1")
    late_range: tuple = measured("late I (median over layers), range over the choices (signed I, |I|)")
    early_per_layer: dict = measured("early I (median, first third) per layer, range over the choices")
    late_per_layer: dict = measured("late I (median, last third) per layer, range over the choices")
    next_layer_late: dict = measured("late I at y = 3 R per window half-height (R), signed I, with t = 0")
    late_per_choice: dict = measured("late I (median over layers) per choice")
    at_default: dict = measured(f"early, late I per layer at the figure's choice ({cg.DEFAULT.label})")
    spans: dict = measured("Ωt span of each layer's record (rad), figure's choice")


def check_c8(runs) -> Verdict:
    table = inertial_table(runs)
    decreasing = {m: [l < e for e, l in zip(early, late)] for m, (early, late, _) in table.items()}
    level = {m: _median(late) for m, (_, late, _) in table.items()}
    # "converges towards a value around I ≈ 0.01" (§3.2): the late medians (median over the
    # layers) within a factor 3 of 0.01.
    near = {m: 0.01 / 3 <= v <= 0.03 for m, v in level.items()}
    parts = {
        # "The inertial number I decreases as a function of time" (§3.2): in every layer, the
        # median over the last third of its record below that over the first third.
        "I decreases in every layer (late median < early median), at every choice":
            all(all(d) for d in decreasing.values()),
        "late I within 0.01 × 3^±1, at every choice": all(near.values()),
    }
    default = table[cg.DEFAULT]
    numbers = C8Numbers(
        choices=len(table),
        choices_vary=f"windows ±{min(cg.WINDOWS):g}–{max(cg.WINDOWS):g} R × signed I or |I| "
                     "× with or without t = 0",
        holds_at=[m.label for m in table if all(decreasing[m]) and near[m]],
        decreasing_at=[m.label for m, d in decreasing.items() if all(d)],
        decreasing_per_layer={
            layer: tuple(sum(d[i] for m, d in decreasing.items() if m.absolute_I is absolute)
                         for absolute in (False, True))
            for i, layer in enumerate(LAYER_NAMES)},
        near_at=[m.label for m, ok in near.items() if ok],
        late_range=tuple(_span(v for m, v in level.items() if m.absolute_I is absolute)
                         for absolute in (False, True)),
        early_per_layer={layer: _span(t[0][i] for t in table.values())
                         for i, layer in enumerate(LAYER_NAMES)},
        late_per_layer={layer: _span(t[1][i] for t in table.values())
                        for i, layer in enumerate(LAYER_NAMES)},
        next_layer_late={m.window: t[1][NEXT_LAYER] for m, t in table.items()
                         if not m.absolute_I and m.with_t0},
        late_per_choice={m.label: v for m, v in level.items()},
        at_default={layer: (default[0][i], default[1][i]) for i, layer in enumerate(LAYER_NAMES)},
        spans=dict(zip(LAYER_NAMES, default[2])),
    )
    return Verdict("C8", all(parts.values()), numbers, parts)


WALL_I = (0.025, 0.1)   # "≈ 0.05": 0.05 × 2^±1


@dataclass
class WallLayerNumbers:
    span: tuple = measured("I at y = R, first and last thirds, range over the choices")
    outside_at: list = measured("choices where a third's I lies outside 0.05 × 2^±1 (its interval reaches in)")
    intervals: dict = measured("I at y = R (first third, last third), 95 % intervals, per choice")
    # what I at y = R is made of (wall_layer_fields): (first third, last third)
    shear: tuple = measured("y = R, ∂Vx/∂y over Ω (first third, last third), figure's choice")
    velocity: tuple = measured("y = R, Vx over Ωx (first third, last third), figure's choice")
    depth: tuple = measured("y = R, h − y (R) (first third, last third), figure's choice")


def check_wall_inertial_number(runs) -> Verdict:
    """Beside C8, whatever the choice of the method: I in the wall layer (y = R) stays ≈ 0.05,
    within the noise of the packings."""
    wall = {m.label: wall_layer_intervals(runs, m) for m in cg.inertial_methods()}
    values = [third[0] for pair in wall.values() for third in pair]
    lo, hi = WALL_I
    parts = {
        # "≈ 0.05": within a factor 2, so that it stays apart from the paper's 0.01 (C8 allows
        # a factor 3 about 0.01, up to 0.03). Both thirds of the record, at every choice: the
        # value, or else its 95 % interval over the packings, within 0.05 × 2^±1.
        "I at y = R within 0.05 × 2^±1 (or its 95 % interval reaching into it) in the first and "
        "the last third, at every choice":
            all(third[2] >= lo and third[1] <= hi for pair in wall.values() for third in pair),
    }
    numbers = WallLayerNumbers(
        span=_span(values),
        outside_at=[label for label, pair in wall.items() if any(not lo <= t[0] <= hi for t in pair)],
        intervals=wall, **wall_layer_fields(runs))
    return Verdict("wall I", all(parts.values()), numbers, parts)


def wall_layer_fields(runs) -> dict:
    """What I at y = R is made of (Eq. 2), at the figure's choice: the medians, over the first
    and the last third of the layer's record (as in layer_thirds), of the ensemble means of
    ∂Vx/∂y / Ω, Vx / (Ω x) and h − y (in R), as WallLayerNumbers' shear, velocity, depth."""
    h = cg.ensemble_inertial(runs)
    data = runs[0][1]
    R, omega = data.radius, data.omega
    record = np.nonzero(np.isfinite(cg.finite_mean(h["I"], axis=0)[:, WALL_LAYER]))[0]
    third = max(len(record) // 3, 1)   # an empty record gives NaNs
    series = {"shear": h["dVx_dy"] / omega,
              "velocity": h["Vx"] / (omega * cg.SLAB_X * R),
              "depth": h["h"] / R - cg.LAYER_Y[WALL_LAYER]}
    out = {}
    for name, values in series.items():
        mean = cg.finite_mean(values[:, :, WALL_LAYER], axis=0)[record]
        out[name] = (
            _median(mean[:third]), _median(mean[-third:]))
    return out


def gradient_ratio(runs, method: cg.Method = cg.DEFAULT):
    """Median over the snapshots `method` reads of (∂Vx/∂x)/(∂Vx/∂y), both rates averaged over
    the ensemble and the layers at each snapshot, and the medians of the two rates (1/s) over
    the same snapshots."""
    ratio, traction, shear = cg.traction_shear_ratio(cg.ensemble_inertial(runs, method))
    ok = np.isfinite(ratio)
    if not ok.any():
        return float("nan"), float("nan"), float("nan")
    return float(np.median(ratio[ok])), float(np.median(traction[ok])), float(np.median(shear[ok]))


def ratio_table(runs) -> dict:
    """gradient_ratio at every choice of cg.ratio_methods() and every Ω of the runs:
    {Method: {rpm: (ratio, ∂Vx/∂x, ∂Vx/∂y)}}."""
    rpms = sorted({r.value("vane.rpm") for r, _ in runs})
    by_rpm = {rpm: [rd for rd in runs if rd[0].value("vane.rpm") == rpm] for rpm in rpms}
    return {m: {rpm: gradient_ratio(by_rpm[rpm], m) for rpm in rpms} for m in cg.ratio_methods()}


def _ratio_group(method: cg.Method) -> str:
    gradient = ("∂Vx/∂y averaged over the layers" if method.gradient == cg.LAYERS
                else "one plane over the depth")
    passage = ("whole record" if method.passage == cg.WHOLE_RECORD
               else f"Ωt ∈ [{method.passage[0]:g}, {method.passage[1]:g})")
    return f"{gradient}, {passage}"


@dataclass
class C9Numbers:
    choices: int = measured("choices")
    choices_vary: str = measured("choices vary")
    above_at: list = measured("choices where the ratio > 5 at every Ω > 600 rpm")
    ratio_range: dict = measured("ratio per rpm, range over the choices")
    ratio_by_group: dict = measured("ratio per rpm, range by gradient and snapshots")
    traction_range: dict = measured("∂Vx/∂x over Ω per rpm, range over the choices")
    shear_range: dict = measured("∂Vx/∂y over Ω per rpm, range over the choices")
    per_choice: dict = measured("median ratio, ∂Vx/∂x (1/s), ∂Vx/∂y (1/s) per choice and rpm")


def check_c9(runs) -> Verdict:
    table = ratio_table(runs)
    rpms = sorted(next(iter(table.values())))
    fast = [rpm for rpm in rpms if rpm > 600]
    above = {m: bool(fast) and all(row[rpm][0] > 5 for rpm in fast) for m, row in table.items()}
    # "for values of Ω over 600 rpm, the ratio of the two gradients is above 5" (§3.2).
    parts = {"(∂Vx/∂x)/(∂Vx/∂y) > 5 at every Ω > 600 rpm, at every choice": all(above.values())}
    omega = {rpm: rpm * 2 * np.pi / 60 for rpm in rpms}   # rad/s
    groups: dict = {}
    for m, row in table.items():
        groups.setdefault(_ratio_group(m), []).append(row)
    numbers = C9Numbers(
        choices=len(table),
        choices_vary=f"∂Vx/∂y averaged over the layers (windows ±{min(cg.WINDOWS):g}–"
                     f"{max(cg.WINDOWS):g} R) or one plane over the depth × the whole "
                     "record with or without t = 0, or Ωt ∈ "
                     f"[{cg.MID_PASSAGE[0]:g}, {cg.MID_PASSAGE[1]:g})",
        above_at=[m.label for m, ok in above.items() if ok],
        ratio_range={rpm: _span(row[rpm][0] for row in table.values()) for rpm in rpms},
        ratio_by_group={group: {rpm: _span(row[rpm][0] for row in rows_) for rpm in rpms}
                        for group, rows_ in groups.items()},
        traction_range={rpm: _span(row[rpm][1] / omega[rpm] for row in table.values()) for rpm in rpms},
        shear_range={rpm: _span(row[rpm][2] / omega[rpm] for row in table.values()) for rpm in rpms},
        per_choice={m.label: row for m, row in table.items()},
    )
    return Verdict("C9", all(parts.values()), numbers, parts)


SQRT_OMEGA_GROWTH = math.sqrt(700 / 500)  # 1.18: a ratio growing as Ω^½, from 500 to 700 rpm


def ratio_growth(runs, method: cg.Method = cg.DEFAULT, resamples: int = BOOTSTRAP_RESAMPLES,
                 seed: int = 0) -> tuple[float, float, float]:
    """The gradient ratio at the largest Ω of the runs over the ratio at the smallest, at
    `method`, and its 95 % bootstrap interval: the packings resampled with replacement, the
    same ones at both rates (each packing runs at both)."""
    rpms = sorted({r.value("vane.rpm") for r, _ in runs})
    by_rpm = {rpm: sorted((rd for rd in runs if rd[0].value("vane.rpm") == rpm),
                          key=lambda rd: rd[0].value("particles.seed")) for rpm in (rpms[0], rpms[-1])}
    ensembles = {rpm: cg.ensemble_inertial(rds, method) for rpm, rds in by_rpm.items()}
    n = min(len(rds) for rds in by_rpm.values())

    def growth(packings) -> float:
        medians = {}
        for rpm, ens in ensembles.items():
            ratio = cg.traction_shear_ratio({key: value[packings] for key, value in ens.items()})[0]
            ratio = ratio[np.isfinite(ratio)]
            medians[rpm] = float(np.median(ratio)) if ratio.size else float("nan")
        return medians[rpms[-1]] / medians[rpms[0]]

    rng = np.random.default_rng(seed)
    boot = np.array([growth(rng.integers(0, n, n)) for _ in range(resamples)])
    lo, hi = np.nanpercentile(boot, [2.5, 97.5])
    return growth(np.arange(n)), float(lo), float(hi)


@dataclass
class RatioGrowthNumbers:
    rpms: tuple = measured("rotation rates compared (rpm)")
    growth_range: tuple = measured("ratio at the larger Ω / at the smaller, range over the choices")
    growth: dict = measured("ratio at the larger Ω / at the smaller, 95 % interval, per choice")
    sqrt_excluded_at: list = measured(
        f"choices where growth as Ω^½ (× {SQRT_OMEGA_GROWTH:.2f}) is excluded (95 %)")


def check_ratio_flat_in_omega(runs) -> Verdict:
    """Beside C9, whatever the choice of the method: the ratio does not grow with Ω, that is, no
    growth stands above the noise of the packings."""
    rpms = sorted({r.value("vane.rpm") for r, _ in runs})
    low, high = rpms[0], rpms[-1]
    growth = {m.label: ratio_growth(runs, m) for m in cg.ratio_methods()}
    parts = {
        # The paper's "for values of Ω over 600 rpm" implies a ratio that grows with Ω, as Ω^½
        # would make it 18 % larger at 700 than at 500 rpm. "Does not grow": at no choice is the
        # ratio at the larger Ω larger beyond the noise of the packings.
        f"ratio at {high:g} rpm not above that at {low:g} rpm beyond the noise (95 % interval "
        "reaching 1), at every choice":
            len(rpms) > 1 and all(lo <= 1.0 for _, lo, _ in growth.values()),
    }
    numbers = RatioGrowthNumbers(
        rpms=(low, high), growth_range=_span(g for g, _, _ in growth.values()), growth=growth,
        sqrt_excluded_at=[label for label, (_, _, hi) in growth.items() if hi < SQRT_OMEGA_GROWTH])
    return Verdict("ratio-Ω", all(parts.values()), numbers, parts)


# ----------------------------------------------------------------------------- C10 (fig. 6)

@dataclass
class C10Numbers:
    mu: float = measured("μ")
    first: tuple = measured("first layer: beads, mean Rθ̇ (m/s)")
    changing: tuple = measured("changing layer: beads, mean Rθ̇ before arrival (m/s)")


def check_c10(runs) -> Verdict:
    run, data = max(runs, key=lambda rd: rd[0].value("contact.mu_wall"))
    g = vd.spin_groups(data)
    first, changing = g["first_mean_spin"], g["changing_mean_spin"]
    # "particles changing layers with high friction coefficient have a spin in the opposite
    # direction ... to the spin of the particle in the layer below or near the boundary" (§4).
    # The sign of Rθ̇ depends on a convention the paper leaves open (its Eq. 8 makes a bead
    # rolling outward have Rθ̇ = ẋ > 0); the claim checked is the opposite sign.
    parts = {"opposite signs of the mean Rθ̇ of the two groups": bool(first * changing < 0)}
    numbers = C10Numbers(mu=float(run.value("contact.mu_wall")), first=(int(len(g["first"])), first),
                         changing=(int(len(g["changing"])), changing))
    return Verdict("C10", all(parts.values()), numbers, parts)
