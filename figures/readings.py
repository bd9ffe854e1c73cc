"""The words of the report: what each figure shows, and a physical reading of a claim that the
model does not reproduce. The measured numbers in a reading are the verdicts' fields (claims.py),
read by name; the few constants of the text (1/(7λ) = 0.17, λ = 0.905 at μ = 0.1, the paper's
0.3 and 0.33) are given with the formula or the sentence they come from."""
from __future__ import annotations

CAPTIONS = {
    "fig01": "The vane (x ∈ [0, 330 R], z ∈ [−80 R, 50 R], y = 0 in the vane frame) and the "
             "random packing of 1500 beads in the box 33 R × 23 R × 26 R at its root, at t = 0.",
    "fig02": "Top views of the flow (vane frame, the vane is y = 0) at four angular "
             "displacements; grey level: the bead's layer (2 R thick) at t = 0. The flow is hit by "
             "the vane, compressed against it by the Coriolis force and stretched radially by the "
             "centrifugal force; layers mix as beads slip between the beads below them.",
    "fig03": "Inertial number I = (∂Vx/∂y) R √(π/(3ΩVx(h − y))) on the slab x = 33 R "
             "(10 R wide), in layers centred at y = R … 7 R, mean of the packings. Gradients are "
             "least-squares fits over the beads within ±2 R of each layer centre; points are "
             "dropped where the window holds fewer than 10 beads, spans less than R/2, or lies "
             "within 2 R of the top of the flow h. The first point, t = 0, is the packing at "
             "rest in the lab frame (Vx = Ωy in the vane frame) before the flow forms. C8 is "
             "read at every window from ±1.5 to ±2.5 R, on I and on |I|, with and without "
             "that point (figures/coarse_graining.py).",
    "fig04": "(a, b) The inertial numbers J = (∂Vy/∂y) R √(π/(3xΩ²(h − y))) and "
             "J' = (∂Vx/∂x) R √(π/(3ΩVx(h − y))) on the same slab; (c) the ratio of the traction "
             "rate ∂Vx/∂x to the shear rate ∂Vx/∂y, both averaged over the packings and the layers "
             "(±2 R windows), at 500 and 700 rpm. C9 is read as well on windows from ±1.5 to "
             "±2.5 R, on one plane fitted over the whole depth, without the t = 0 point and "
             "over the mid-passage Ωt ∈ [1, 2) (figures/coarse_graining.py).",
    "fig05": "Effective friction Σ|T|/ΣN over the pressing (N > 0) bead-vane contacts of the probe "
             "(x ∈ [40 R, 60 R], z ∈ [3 R, 23 R]) in 1 ms blocks, one packing per μ; the legend "
             "gives, relative to the mean, the standard deviation, the largest excursion and the "
             "standard deviation of the fast part (about a 5 ms moving mean), over the blocks "
             "where the probe holds at least a quarter of its peak contact count. The claim is "
             "judged over the 3 packings of every μ of fig. 8.",
    "fig06": "Spin velocity Rθ̇ = −R(ω_z − Ω) of three beads of the first layer (touching the "
             "vane during at least 80 % of Ωt ∈ [0.3, 2.5] rad) and three beads that come down "
             "from an upper layer onto the vane (dot: arrival). Rθ̇ = ẋ is rolling without "
             "sliding on the vane; with this sign convention (the one of the paper's Eq. 8) a "
             "bead rolling outward has Rθ̇ > 0.",
    "fig07": "Measured in place of the paper's schematic: mean Rθ̇ and mean radial velocity ẋ "
             "per layer (2 R thick, counted from the vane) over the beads still on the vane, "
             "Ωt ∈ [0.3, 2.5] rad, for μ = 0.1 and 0.8. Error bars: standard error over the "
             "(bead, snapshot) samples, which are correlated, so the bars are lower bounds.",
    "fig08": "Mean effective friction of each run over the probe's pressing bead-vane contacts, mean of "
             "the packings with its 95 % interval: SPEC's μeff = Σ_t Σ|T| / Σ_t ΣN (Eq. 7, the "
             "magnitudes of the tangential forces added), rotations free and blocked, and for "
             "the free rotations the net friction |Σ_t ΣT⃗| / Σ_t ΣN (the magnitude of their "
             "vector sum); thin lines: the continuous two-segment least-squares fits over the "
             "free-rotation ensembles.",
    "fig09": "The free-rotation runs of fig. 8: mean effective friction (dots: SPEC's "
             "Σ|T|/ΣN; open triangles: the net friction |ΣT⃗|/ΣN) against the mean sliding ratio "
             "Rs = ⟨|ẋ − Rθ̇|/|ẋ|⟩ of the beads touching the vane in the probe.",
    "fig10": "Mean effective friction at μ = 0.4 for Kt from 0.1 Kn to Kn (the default is "
             "2(1 − ν)/(2 − ν) Kn = 0.82 Kn), mean of the packings with 95 % intervals.",
    "fig11": "Share of the bead-bead contacts that are at the Coulomb limit, counted over every "
             "time step of the run, in five radial bins of 66 R along the vane (μ' = 0.4, "
             "500 rpm, rotations free, one packing).",
    "convergence": "The time-step error of the runs of fig. 8 (μ' = 0.2, 500 rpm, until every "
                   "bead has left the vane or 0.1 s) at μ = 0.3 and 0.8, rotations free and "
                   "blocked, with dt from tc/12.5 to tc/400 (default tc/50): the error of (a) "
                   "μeff and (b) the net friction and the sliding ratio Rs, relative to their "
                   "dt → 0 limits (mean over the packings of each run's value minus its own "
                   "limit, ± twice the standard error; lines: the fitted C dt²), and (c) the "
                   "energy ledger's largest residual over a run, relative to the vane's work "
                   "(docs/time-step.md).",
    "fig12": "Frictional dissipation Ef (all contacts, cumulated) plus rotational kinetic energy "
             "Er when the beads' mean radial position reaches 166 R, μ' = 0.4, one packing per "
             "point; (b) the same divided by the work W the vane has done by then.",
}


def reading(claim: str, verdict, net=None) -> str:
    """Physical reading of a claim the runs do not reproduce ('' when it holds). `net`: the
    verdict of claims.check_net_saturation (C1 read on the net force), or None without it."""
    if verdict.holds:
        return ""
    write = READINGS.get(claim)
    if not write:
        return ""
    return write(verdict.numbers, net) if claim in NET_READINGS else write(verdict.numbers)


def _ci(pair) -> str:
    return f"[{pair[0]:.3f}, {pair[1]:.3f}]"


def _c1(n, net=None):
    spec = (
        f"Read as SPEC's Eq. 7, μeff = Σ|T|/ΣN, the transition is there: μeff follows μ (slope "
        f"{n.slope_below:.2f}) up to μ* = {n.knee:.2f}, where the beads at the wall start "
        "to roll (fig. 9: Rs falls from about 0.9 to 0.1 between μ = 0.05 and 0.4). But above μ* "
        f"the slope only falls to {n.slope_above:.2f}: μeff keeps growing with μ instead "
        "of saturating. ")
    if net is None:
        return spec + (
            "(The net friction |ΣT⃗|/ΣN, which tells the magnitudes of the tangential forces from "
            "their vector sum, is not in these run files: they were made by an engine older than "
            "probe_sum_Tx/Tz.) A bead rolling alone on the vane needs only T/N = 1/(7λ) = 0.17; "
            "in the dense flow the second layer spins the other way (fig. 7) and brakes the "
            "first layer's rolling, and a stuck contact supplies that braking up to μN.")
    m = net.numbers
    per_mu = m.per_mu
    top = max(per_mu)
    share = m.share_free
    blocked = m.share_blocked or {}
    means = {mu: value[0] for mu, value in share.items()}
    verdict = ("the claim is reproduced" if net.holds
               else "the claim is not reproduced either, as checked")
    text = spec + (
        "Read on the net force, |ΣT⃗|/ΣN (the magnitude of the vector sum of the same tangential "
        f"forces), {verdict}: it follows μ (slope {m.slope_below:.2f}) up to "
        f"μ* = {m.knee:.3f} {_ci(m.knee_ci)}, then its slope falls to "
        f"{m.slope_above:.3f} ({m.slope_ratio:.2f} of the slope below), "
        f"at {m.plateau:.3f} {_ci(m.plateau_ci)} "
        f"at the knee and {per_mu[top][0]:.3f} ± {per_mu[top][1]:.3f} at μ = {top:g} (the "
        "paper: 'a saturation ... towards a value here around 0.3'). "
        "The two readings part where the tangential forces stop pointing one way: "
        f"|ΣT⃗|/Σ|T| is {min(means.values()):.2f}-{max(means.values()):.2f} with rotations free "
        f"(smallest at μ = {min(means, key=means.get):g})")
    if blocked:
        lo = min(v[0] for v in blocked.values())
        text += f", but at least {lo:.3f} with rotations blocked, where every contact slides"
    text += (
        ". Above μ* the beads at the wall roll and their contacts stick; the tangential force of "
        "a stuck contact is a spring (Kt on the accumulated δt) with no tangential dashpot (SPEC "
        "§3), so it rings: its direction fluctuates about the mean. The magnitudes then add up "
        "in Σ|T| (more so at larger μ, presumably because the Coulomb cap μN lets larger swings "
        "stay stuck), "
        "while the net force, what actually holds the flow back, saturates. The net plateau is "
        "above the 0.17 (T/N = 1/(7λ)) of a bead rolling alone on the vane: in the dense flow "
        "the second layer spins the other way (fig. 7) and brakes the first layer's rolling. "
        "SPEC reads the paper's Eq. 7 as the sum of the magnitudes; the paper's plateau near 0.3 "
        "matches the net force. The verdict above is SPEC's reading and stays a failure.")
    return text + (" (μeff is slightly above μ at small μ, by about 2 %: the normal force of "
                   "Eq. 1 goes negative at the end of a collision and lowers ΣN.)")


def _c4(n, net=None):
    text = (
        f"Rs does fall with μ (rank correlation {n.spearman:.2f}), down to "
        f"{n.smallest_rs:.3f} at μ = {n.at_mu:g}, but SPEC's μeff = Σ|T|/ΣN there is "
        f"{n.mu_eff_there:.2f}, not 0.33: it keeps growing with μ (see C1).")
    if net is None:
        return text + " (No net friction |ΣT⃗|/ΣN in these run files: older engine.)"
    value = net.numbers.per_mu.get(n.at_mu)
    if value is None:
        return text
    return text + (
        f" The net friction |ΣT⃗|/ΣN there is {value[0]:.3f} ± {value[1]:.3f} (95 %), within "
        f"{abs(value[0] - 0.33):.2f} of the paper's 0.33: read on the net force, the saturation "
        "as Rs → 0 is reproduced; Σ|T| adds the ringing of the stuck tangential springs of the "
        "rolling beads (see C1).")


def _range(pair, digits: int = 3) -> str:
    """'lo–hi' (or 'lo to hi' when lo is negative), one number when both round alike."""
    lo, hi = (f"{v:.{digits}f}" for v in pair)
    if lo == hi:
        return lo
    return f"{lo} to {hi}" if pair[0] < 0 else f"{lo}–{hi}"


def _choices(labels) -> str:
    return "; ".join(labels) if labels else "none"


def _c8(n):
    count, half = n.choices, n.choices // 2
    signed, absolute = n.late_range
    near = n.near_at
    others = "above it at the others" if min(signed[0], absolute[0]) > 0.01 / 3 else \
        "outside it at the others"
    per_layer = "; ".join(f"{layer}: {a} and {b}" for layer, (a, b) in
                          n.decreasing_per_layer.items())
    early = n.early_per_layer
    upper = ", ".join(f"{layer}: {_range(v)}" for layer, v in list(early.items())[2:])
    next_layer = n.next_layer_late
    span = n.spans
    return (
        f"Over the {count} choices of the method ({n.choices_vary}; the paper gives none), "
        f"C8 holds at: {_choices(n.holds_at)}. In the last "
        f"third of the record I (median over the layers) is {_range(signed)} signed and "
        f"{_range(absolute)} as |I|: within a factor 3 of the paper's 0.01 at {len(near)} of "
        f"the {count} choices, {others}. It decreases in every layer at: "
        f"{_choices(n.decreasing_at)}. The number of choices "
        f"where it decreases, per layer, of {half} signed and {half} as |I|: {per_layer}. "
        "During the impact of the vane the signed I of the upper layers swings through 0, so "
        f"their early medians are near 0 or below (early I over the choices, {upper}); read "
        "as |I|, they decrease at more choices (the counts above). The window around "
        "y = 3 R reaches the wall layer (centres at y ≈ R; it slips on the second) at a "
        "half-height of 2 R, and its late I jumps with it ("
        + ", ".join(f"±{w:g} R: {v:.3f}" for w, v in next_layer.items())
        + "). What holds at every choice, checked on its own above: I in the wall layer stays "
        "≈ 0.05, not 0.01. The passage read here is Ωt up to "
        f"{max(hi for _, hi in span.values()):.1f} rad (the paper's caption's 't = 0.015 s' "
        "may be a shorter window).")


def _c9(n):
    ranges = n.ratio_range

    def at(table, unit=""):
        return ", ".join(f"{_range(table[rpm], 2)}{unit} at {rpm:g} rpm" for rpm in ranges)

    by_group = "; ".join(f"{group}: {at(values)}" for group, values in
                         n.ratio_by_group.items())
    return (
        "The flow is traction-dominated, by a factor that depends on the method more than on "
        f"Ω. Over the {n.choices} choices of the method ({n.choices_vary}; the paper gives "
        f"none) the ratio is {at(ranges)}; by estimate, {by_group}. A window that holds the "
        "wall layer and beads of the next (the windows around y = R, and those around 3 R "
        "from ±2 R on) measures the slip between them as shear, "
        "which raises ∂Vx/∂y and lowers the ratio; one plane over the whole depth spreads that "
        "slip over the depth; the mid-passage leaves out the impact and the thinning tail of "
        "the flow. Above 5 at every Ω > 600 rpm at: "
        f"{_choices(n.above_at)}. What holds at "
        "every choice, checked on its own above: the ratio does not grow with Ω. Both rates "
        "scale with Ω: ∂Vx/∂x = "
        f"{at(n.traction_range, ' Ω')}, close to λΩ, "
        "λ = √(1 + μ²) − μ = 0.905 the growth rate of a bead sliding out at μ = 0.1 "
        "(x ∝ e^{λΩt}), and ∂Vx/∂y = "
        f"{at(n.shear_range, ' Ω')}. With gravity and "
        "the contact time negligible against 1/Ω, nothing else sets a time scale, so the "
        "ratio cannot grow with Ω as the paper's 'above 600 rpm' implies.")


def _c6(n):
    ratios = n.drop_ratio
    lo, hi = min(ratios.values()), max(ratios.values())
    return (
        "The share of sliding bead-bead contacts does not drop with μ: from the smallest to the "
        f"largest μ it changes by a factor {lo:.2f} to {hi:.2f} across the bins, and stays "
        "between about 75 % (root of the vane, where the packing is dense) and 100 % (outer "
        "bins). It does differ along the vane, as the paper says. A reading: beads that roll "
        "side by side on the vane spin the same way, so at their mutual contact the two surfaces "
        "move in opposite directions and the contact slides whatever μ'; the rolling transition "
        "at the wall (larger μ) makes such contacts more common, not less. In the outer bins the "
        "flow is a dilute stream of beads whose brief collisions reach the Coulomb limit.")


READINGS = {"C1": _c1, "C4": _c4, "C6": _c6, "C8": _c8, "C9": _c9}
NET_READINGS = {"C1", "C4"}   # readings that take the net-friction verdict too

NOTES = {
    "C3": "The slow part of these fluctuations is a drift: above μ* μeff(t) is highest while the "
          "dense flow crosses the probe and falls towards the single-bead rolling value "
          "1/(7√(5/7)) = 0.17 as the flow thins out (fig. 5); the fast part, about a 5 ms "
          "moving mean, grows too, from under 1 % to several %.",
    "C7": "Read on the share of the vane's work: in joules every energy of the flow scales as Ω² "
          "(all velocities scale with Ω), so the saturated Ef + Er in joules grows with Ω "
          "(spread over Ω given above) while its share of W is the same at every Ω. Above the "
          "transition Ef itself falls (the beads at the wall stop sliding) while Er grows.",
    "C10": "Signs: here Rθ̇ = −R(ω_z − Ω), so that Rθ̇ = ẋ is rolling without sliding as in the "
           "paper's Eq. 8; a bead rolling outward on the vane then has Rθ̇ > 0, the opposite of "
           "the signs the paper quotes for fig. 6. What is checked is that the two groups spin "
           "in opposite directions: the beads coming down onto the vane counter-rotate like the "
           "second layer of fig. 7, whose spin is opposite to the first layer's.",
}


def note(claim: str) -> str:
    return NOTES.get(claim, "")
