"""figures/out/REPORT.md: every figure, the paper's claim beside it, what was measured here and
whether the claim holds. All numbers are computed from the run files when the report is built."""
from __future__ import annotations

import datetime
import math

import numpy as np

import catalog
import claims
import readings
import time_step
import vanedem_data as vd

# The check of each claim of SPEC §6; which figure shows it, and on which runs it is judged, is
# the catalog's (catalog.FIGURES, catalog.claim_figures).
CHECKS = {
    "C1": claims.check_c1, "C2": claims.check_c2, "C3": claims.check_c3, "C4": claims.check_c4,
    "C5": claims.check_c5, "C6": claims.check_c6, "C7": claims.check_c7, "C8": claims.check_c8,
    "C9": claims.check_c9, "C10": claims.check_c10,
}


def claim_runs(claim: str) -> list:
    """The runs a claim is judged on: its figure's (catalog.claim_figures), with free rotations
    only for C3 (fig. 5's claim over the fig. 8 sweep)."""
    runs = vd.figure_runs(catalog.claim_figures()[claim])
    if claim == "C3":
        runs = [rd for rd in runs if rd[0].value("run.rotations") is True]
    return runs


def fmt(value, digits: int = 3) -> str:
    """Compact text of a number, a pair, or a nested table of them."""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        if math.isnan(value):
            return "n/a"
        return f"{value:.{digits}g}"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, tuple):
        return "(" + ", ".join(fmt(v, digits) for v in value) + ")"
    if isinstance(value, list):
        return "[" + ", ".join(fmt(v, digits) for v in value) + "]"
    if isinstance(value, dict):
        return "; ".join(f"{fmt(k)}: {fmt(v, digits)}" for k, v in value.items())
    return str(value)


KEY_NUMBERS = {
    "C1": lambda n: (f"μ* = {n.knee:.3f} {fmt(n.knee_ci)}, slope {n.slope_below:.2f} "
                     f"below, {n.slope_above:.2f} above; μeff(0.8) = "
                     f"{n.per_mu.get(0.8, (float('nan'),))[0]:.2f}"),
    "C2": lambda n: f"max |μeff/μ − 1| = {n.max_deviation:.3f}",
    "C3": lambda n: (f"σ/mean ≤ {n.low_std:.3f} for μ ≤ 0.2; excursions up "
                     f"to {n.high_max:.2f} above"),
    "C4": lambda n: (f"Rs → {n.smallest_rs:.3f} at μ = {n.at_mu:g}, where μeff = "
                     f"{n.mu_eff_there:.2f}"),
    "C5": lambda n: (f"μeff spans {n.spread:.3f} over Kt (95 % half-width "
                     f"{n.combined_half_width:.3f})"),
    "C6": lambda n: (f"largest/smallest-μ ratio {fmt(min(n.drop_ratio.values()))}"
                     f"–{fmt(max(n.drop_ratio.values()))}; bins differ by "
                     f"{n.spread:.2f}"),
    "C7": lambda n: (f"saturated (Ef + Er)/W = {fmt(list(n.shares.values()))} "
                     f"over Ω; blocked Ef grows ×{min(n.growth_blocked.values()):.2f}"),
    "C8": lambda n: (
        "late I (median over layers) "
        + fmt_range(*n.late_range)
        + f" over {n.choices} choices of the method; decreasing in every layer at "
        f"{len(n.decreasing_at)} of them"),
    "C9": lambda n: (
        "ratio " + ", ".join(f"{fmt_range(v, digits=2)} at {rpm:g} rpm"
                             for rpm, v in n.ratio_range.items())
        + f" over {n.choices} choices of the method; > 5 above 600 rpm at "
        f"{len(n.above_at)} of them"),
    "C10": lambda n: (f"first layer {n.first[1]:+.2f} m/s, "
                      f"changing layer {n.changing[1]:+.2f} m/s"),
}


def fmt_range(*pairs, digits: int = 3) -> str:
    """'lo–hi' over the (lo, hi) pairs given."""
    lo, hi = min(p[0] for p in pairs), max(p[1] for p in pairs)
    return f"{lo:.{digits}f}–{hi:.{digits}f}"


# What the model gives beside a claim at every choice of the method, checked on the claim's runs
COMPANIONS = {"C8": claims.check_wall_inertial_number, "C9": claims.check_ratio_flat_in_omega}

# (what was measured, the statement in a few words)
COMPANION_KEY_NUMBERS = {
    "wall I": lambda n: (
        "I at y = R "
        + fmt_range(n.span), "≈ 0.05"),
    "ratio-Ω": lambda n: (
        "ratio at {1:g} / at {0:g} rpm ".format(*n.rpms)
        + fmt_range(n.growth_range,
                    digits=2), "does not grow with Ω"),
}


def verdict_word(v) -> str:
    return "**holds**" if v.holds else "**does not hold**"


def net_key_numbers(net, verdict) -> str:
    """The net-friction reading's numbers for the summary row of C1 or C4."""
    n = net.numbers
    if verdict.claim == "C1":
        word = "saturates" if net.holds else "does not saturate as checked"
        per_mu = n.per_mu
        top = max(per_mu)
        return (f"; net |ΣT|/ΣN {word}: {n.plateau:.3f} "
                f"{fmt(n.plateau_ci)} at μ* = {n.knee:.3f} "
                f"{fmt(n.knee_ci)}, slope {n.slope_above:.2f} above, "
                f"{per_mu[top][0]:.3f} ± {per_mu[top][1]:.3f} at μ = {top:g}")
    mu = verdict.numbers.at_mu
    value = n.per_mu.get(mu)
    return f"; net |ΣT|/ΣN there {value[0]:.2f}" if value else ""


def net_section(net, missing: str) -> list[str]:
    """Lines of the net-friction reading under C1 (not SPEC's Eq. 7, not part of the verdict)."""
    title = "#### The same runs read on the net force: " + claims.TEXT["net"]
    if net is None:
        return [title, "", f"Not available: {missing}", ""]
    lines = [title, "",
             "Not SPEC's definition and not part of the verdict above: |Σ_t ΣT⃗| / Σ_t ΣN, the "
             "magnitude of the vector sum of the tangential forces over the probe's bead-vane "
             "contacts (`probe_sum_Tx`, `probe_sum_Tz`), with the knee fit and the bootstrap of "
             "C1. Statements checked (tolerances in `figures/claims.py`, "
             "`check_net_saturation`; tested in `tests/python/test_claims.py`): "
             + verdict_word(net) + ".", ""]
    lines += [f"- {'✔' if ok else '✘'} {part}" for part, ok in net.parts.items()]
    lines += ["", "Measured:", ""]
    lines += [f"- {name}: {fmt(value)}" for name, value in claims.rows(net.numbers)]
    return lines + [""]


def time_step_section(study) -> list[str]:
    """The convergence study: each statistic's error at the default dt (figures/time_step.py)."""
    n = study[0].values.shape[1]
    default = time_step.DEFAULT_DT_FRACTION
    runs = sum(c.values.size for c in study if c.statistic == time_step.STATISTICS[0].name)
    lines = [f"## {catalog.FIGURES['convergence'].title}", "",
             "![convergence](convergence.png)", "", readings.CAPTIONS["convergence"], "",
             f"Runs: {runs} of `experiments/convergence.toml` ({n} packings per point, dt from "
             f"{time_step.dt_label(study[0].dt_fractions[0])} to "
             f"{time_step.dt_label(study[0].dt_fractions[-1])}). Every packing's values at all the "
             "steps are fitted at once with its own dt → 0 limit and a common C dt² (the "
             "scheme's order); the error at tc/50 is C (tc/50)², with twice its standard error "
             "from the fit's residuals (the flow's run-to-run noise). A first-order term B dt, "
             "fitted beside C dt², is given at tc/50 the same way: a scheme of first order would "
             "show there. Steps resolved: where the mean error over the packings stands above "
             "twice its standard error.", "",
             "| statistic | case | at tc/50, mean | dt → 0 | error at tc/50 | first-order term at tc/50 | steps resolved |",
             "|---|---|---|---|---|---|---|"]
    ledger = []
    for c in study:
        value = float(np.nanmean(c.values[c.at(default)]))
        if c.limit == 0.0:   # the ledger residual: an error itself
            ledger.append(c)
            continue
        error, se = c.error_at(default)
        b, b_se = c.first_order_at(default)
        name = c.statistic.replace("|", "\\|")
        lines.append(f"| {name} | {c.case} | {value:.4f} | {c.limit:.4f} | "
                     f"{100 * error:+.3f} % ± {200 * se:.3f} % | {100 * b:+.2f} % ± {200 * b_se:.2f} % | "
                     f"{int(c.resolved.sum())} of {len(c.dt_fractions)} |")
    within = time_step.largest_error(study, default)
    lines += ["", (f"Every probe statistic lies within {100 * within:.2f} % of its dt → 0 limit "
                   "at tc/50, twice the standard error included (SPEC asks for 1 %)."
                   if within < 0.01 else
                   f"Not every probe statistic lies within 1 % of its dt → 0 limit at tc/50: the "
                   f"largest error, twice its standard error included, is {100 * within:.2f} %."),
              "", "The energy ledger's largest residual over a run, relative to the vane's work "
              "(mean of the packings), and its order (least-squares slope of log residual against "
              "log dt over all the steps):", "",
              "| case | at tc/50 | at " + time_step.dt_label(study[0].dt_fractions[-1]) + " | order |",
              "|---|---|---|---|"]
    for c in ledger:
        lines.append(f"| {c.case} | {c.errors[c.at(default)]:.2e} | {c.errors[-1]:.2e} | {c.order:.2f} |")
    return lines + [""]


def companion_section(companion) -> list[str]:
    """Lines of what holds at every choice of the method, under C8 or C9 (not part of the
    claim's verdict)."""
    lines = [f"#### What holds at every choice of the method: {companion.text}", "",
             "Not a claim of the paper and not part of the verdict above: what the model gives "
             "whatever the choice (tolerances in `figures/claims.py`; tested in "
             f"`tests/python/test_claims.py`): {verdict_word(companion)}.", ""]
    lines += [f"- {'✔' if ok else '✘'} {part}" for part, ok in companion.parts.items()]
    lines += ["", "Measured:", ""]
    lines += [f"- {name}: {fmt(value)}" for name, value in claims.rows(companion.numbers)]
    return lines + [""]


def main():
    verdicts, companions = {}, {}
    for claim in CHECKS:
        runs = claim_runs(claim)
        verdicts[claim] = CHECKS[claim](runs)
        if claim in COMPANIONS:
            companions[claim] = COMPANIONS[claim](runs)
    net, missing = None, ""
    try:
        net = claims.check_net_saturation(vd.figure_runs("fig08"))
    except vd.MissingSeries as error:   # runs made before the engine wrote the vector sum of T
        missing = str(error)
        print(f"report: no net-friction reading: {missing}")
    any_run = vd.figure_runs("fig08")[0][1]
    all_runs = sorted({run_file for figure, entry in catalog.FIGURES.items() if entry.paper
                       for run_file in (str(vd.run_path(r)) for r, _ in vd.figure_runs(figure))})
    wall = sum(float(vd.RunData(p).attrs.get("wall_time", 0.0)) for p in all_runs)
    lines = [
        "# Figures and the paper's claims, as this engine reproduces them",
        "",
        f"Generated by `figures/report.py` on {datetime.date.today().isoformat()} from the runs in "
        f"`build/runs/` (engine {any_run['engine_version']}, source {any_run['source_revision']}). "
        "Paper: Materials 2011, 4 (rolling transition along a rotating wall). Claims: SPEC §6. "
        "Intervals are 95 %: Student t over the packings for means, bootstrap over the packings "
        "for fitted values.",
        "",
        f"{len(all_runs)} runs, {wall / 60:.1f} min of engine wall-clock time in all (one core "
        "each).",
        "",
        "| claim | paper | here | measured |",
        "|---|---|---|---|",
    ]
    for claim, v in verdicts.items():
        measured = KEY_NUMBERS[claim](v.numbers)
        if net is not None and claim in ("C1", "C4"):
            measured += net_key_numbers(net, v)
        if claim in companions:
            c = companions[claim]
            numbers, statement = COMPANION_KEY_NUMBERS[c.claim](c.numbers)
            measured += (f"; {numbers} at every choice ({statement}: "
                         f"{'holds' if c.holds else 'does not hold'})")
        cells = [claim, v.text, verdict_word(v), measured]
        lines.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    lines.append("")
    lines += time_step_section(time_step.study())
    for figure, entry in catalog.FIGURES.items():
        if not entry.paper:
            continue
        lines += [f"## {figure}: {entry.title}", "", f"![{figure}]({figure}.png)", ""]
        lines += [readings.CAPTIONS[figure], ""]
        runs = vd.figure_runs(figure)
        lines += [f"Runs: {len(runs)} of `experiments/{runs[0][0].experiment}.toml`.", ""]
        for claim in entry.claims:
            v = verdicts[claim]
            lines += [f"### {claim}: {v.text}", "", f"Verdict: {verdict_word(v)}.", ""]
            for part, ok in v.parts.items():
                lines.append(f"- {'✔' if ok else '✘'} {part}")
            lines.append("")
            lines.append("Measured:")
            lines.append("")
            for name, value in claims.rows(v.numbers):
                lines.append(f"- {name}: {fmt(value)}")
            lines.append("")
            if claim == "C1":
                lines += net_section(net, missing)
            if claim in companions:
                lines += companion_section(companions[claim])
            text = readings.reading(claim, v, net)
            if text:
                lines += [f"Reading: {text}", ""]
            if readings.note(claim):
                lines += [f"Note: {readings.note(claim)}", ""]
    out = vd.out_dir() / "REPORT.md"
    out.write_text("\n".join(lines))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
