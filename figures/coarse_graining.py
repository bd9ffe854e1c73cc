"""Coarse-grained fields on a slab across the flow (SPEC §4, figs 3 and 4): velocity gradients
fitted to the bead snapshots, and from them the inertial numbers I, J and J' (paper Eqs. 2-6).

The paper does not say how it estimated the gradients, nor over which snapshots it read them;
the choices that change the numbers are the fields of Method:

- gradient: LAYERS, a least-squares plane fitted in a window of ±window R around each layer
  centre y_c (the layers' values averaged where one number is wanted), or DEPTH, one plane
  fitted over the slab's whole depth (every layer then has the same gradient). The first
  layer touches the vane and slips on the second, so a window that holds the wall layer and
  beads of the next (the windows around y = R, and those around y = 3 R from a half-height of
  2 R) measures the slip between them as shear.
- window: the half-height of the LAYERS windows, in R (none for DEPTH).
- absolute_I: |I| in place of the signed I (during the impact the signed I of the upper
  layers swings through 0).
- with_t0: keep the snapshot at t = 0 (beads at rest in the lab frame, so Vx = Ωy in the vane
  frame before the flow forms).
- passage: the range of Ωt (rad) of the snapshots read, [start, end); MID_PASSAGE is the dense
  flow across the slab.

Everything is SI unless a name says "_in_R" (multiples of the bead radius R) or the comment
says R.
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

SLAB_X = 33.0                      # slab position, in R (SPEC §4)
SLAB_HALF_WIDTH = 5.0              # slab half-width in x, in R (10 R wide, like the probe)
LAYER_Y = (1.0, 3.0, 5.0, 7.0)     # layer centres, in R (SPEC §4)
MIN_BEADS = 10          # fewer beads in a window give no gradient
MIN_SPREAD = 0.5        # nor do beads whose y (or x) spread, std in R, is under this: one layer
MIN_DEPTH = 2.0         # nor a layer centre less than this (in R) under the top of the flow h

LAYERS = "layers"       # a plane fitted around each layer centre
DEPTH = "depth"         # one plane fitted over the slab's whole depth

LAYER_WINDOW = 2.0                          # default half-height of a layer's window, in R
WINDOWS = (1.5, 1.75, 2.0, 2.25, 2.5)       # the defensible half-heights, in R
WHOLE_RECORD = (0.0, math.inf)              # Ωt range (rad) of every snapshot
MID_PASSAGE = (1.0, 2.0)                    # Ωt range (rad) of the dense flow across the slab


@dataclass(frozen=True)
class Method:
    """The choices of the coarse-graining and of the snapshots read (module docstring)."""
    gradient: str = LAYERS
    window: float | None = LAYER_WINDOW     # in R; None with DEPTH
    absolute_I: bool = False
    with_t0: bool = True
    passage: tuple[float, float] = WHOLE_RECORD

    def __post_init__(self):
        if self.gradient not in (LAYERS, DEPTH):
            raise ValueError(f"gradient must be {LAYERS!r} or {DEPTH!r}, not {self.gradient!r}")
        if (self.window is None) != (self.gradient == DEPTH):
            raise ValueError("a window half-height goes with the LAYERS gradient, and only there")

    @property
    def label(self) -> str:
        parts = [f"±{self.window:g} R windows" if self.gradient == LAYERS
                 else "one plane over the depth"]
        if self.absolute_I:
            parts.append("|I|")
        if self.passage != WHOLE_RECORD:
            parts.append(f"Ωt ∈ [{self.passage[0]:g}, {self.passage[1]:g})")
        elif not self.with_t0:
            parts.append("without t = 0")
        return ", ".join(parts)


DEFAULT = Method()   # what figs 3 and 4 draw


def inertial_methods() -> list[Method]:
    """The defensible readings of I in each layer (claim C8): every window half-height, signed
    and |I|, with and without the t = 0 snapshot, over the whole record (C8 is about the trend
    in time)."""
    return [Method(LAYERS, w, absolute, t0)
            for w, absolute, t0 in itertools.product(WINDOWS, (False, True), (True, False))]


def ratio_methods() -> list[Method]:
    """The defensible readings of the ratio (∂Vx/∂x)/(∂Vx/∂y) (claim C9): the layer-averaged
    gradient at every window half-height and the one plane over the depth, each over the whole
    record with and without t = 0, and over the mid-passage."""
    gradients = [(LAYERS, w) for w in WINDOWS] + [(DEPTH, None)]
    return [Method(g, w, with_t0=t0, passage=passage)
            for g, w in gradients
            for t0, passage in ((True, WHOLE_RECORD), (False, WHOLE_RECORD), (False, MID_PASSAGE))]


# ---------------------------------------------------------------------------------- fitting

def linear_fit(positions, values):
    """Least-squares linear field values ≈ a + G (r − r̄) over the given beads.
    Returns (a, G) with G[i, j] = ∂v_i/∂r_j, or NaNs when the beads do not span 3-D."""
    positions = np.asarray(positions, dtype=float)
    values = np.asarray(values, dtype=float)
    nv = values.shape[1]
    if len(positions) < 4:
        return np.full(nv, np.nan), np.full((nv, 3), np.nan)
    centred = positions - positions.mean(axis=0)
    design = np.hstack([np.ones((len(positions), 1)), centred])
    coef, _, rank, _ = np.linalg.lstsq(design, values, rcond=None)
    if rank < 4:
        return np.full(nv, np.nan), np.full((nv, 3), np.nan)
    return coef[0], coef[1:].T


def _plane_gradients(position, velocity, beads, radius):
    """(∂Vx/∂x, ∂Vx/∂y, ∂Vy/∂y) of the plane fitted to the selected beads; NaNs when they are
    under MIN_BEADS or spread less than MIN_SPREAD R in x or y."""
    if beads.sum() < MIN_BEADS or np.min(np.std(position[beads, :2], axis=0)) < MIN_SPREAD * radius:
        return np.nan, np.nan, np.nan
    _, grad = linear_fit(position[beads], velocity[beads, :2])
    return grad[0, 0], grad[0, 1], grad[1, 1]


def slab_fields(position, velocity, active, x0, layers, radius, method: Method = DEFAULT):
    """Fields of one snapshot on the slab |x − x0| <= SLAB_HALF_WIDTH R.

    position, velocity: [N, 3] vane frame; active: [N] bool (beads still on the vane).
    layers: y of the layer centres (m). Returns a dict of arrays over the layers:
    h (top of the flow, largest y + R in the slab), Vx (mean radial velocity of the slab),
    dVx_dx, dVx_dy, dVy_dy (1/s): with method.gradient LAYERS the plane fitted over
    |y − y_c| <= method.window R, with DEPTH the plane fitted over the whole slab; NaN where the
    beads fitted are under MIN_BEADS or span under MIN_SPREAD R in x or y, or where the layer
    centre lies within MIN_DEPTH R of the top of the flow.
    """
    layers = np.asarray(layers, dtype=float)
    in_slab = active & (np.abs(position[:, 0] - x0) <= SLAB_HALF_WIDTH * radius)
    out = {k: np.full(len(layers), np.nan) for k in ("h", "Vx", "dVx_dx", "dVx_dy", "dVy_dy")}
    if not in_slab.any():
        return out
    out["h"][:] = np.max(position[in_slab, 1]) + radius
    out["Vx"][:] = np.mean(velocity[in_slab, 0])
    if method.gradient == DEPTH:
        whole_depth = _plane_gradients(position, velocity, in_slab, radius)
    for i, yc in enumerate(layers):
        if out["h"][i] - yc < MIN_DEPTH * radius:
            continue
        if method.gradient == DEPTH:
            gradients = whole_depth
        else:
            window = in_slab & (np.abs(position[:, 1] - yc) <= method.window * radius)
            gradients = _plane_gradients(position, velocity, window, radius)
        out["dVx_dx"][i], out["dVx_dy"][i], out["dVy_dy"][i] = gradients
    return out


def inertial_numbers(fields, x, y, omega, radius):
    """I, J, J' of SPEC §4 (Eqs. 2-6) from slab fields at layers y (m), slab position x (m):
    I  = (∂Vx/∂y) R √(π / (3 Ω Vx (h − y)))
    J  = (∂Vy/∂y) R √(π / (3 x Ω² (h − y)))
    J' = (∂Vx/∂x) R √(π / (3 Ω Vx (h − y)))
    NaN where Vx <= 0 or h <= y."""
    y = np.asarray(y, dtype=float)
    depth = fields["h"] - y
    with np.errstate(invalid="ignore", divide="ignore"):
        ok_i = (fields["Vx"] > 0) & (depth > 0)
        scale_i = np.where(ok_i, np.sqrt(np.pi / (3 * omega * fields["Vx"] * depth)), np.nan)
        ok_j = depth > 0
        scale_j = np.where(ok_j, np.sqrt(np.pi / (3 * x * omega**2 * depth)), np.nan)
    return {"I": fields["dVx_dy"] * radius * scale_i,
            "J": fields["dVy_dy"] * radius * scale_j,
            "Jp": fields["dVx_dx"] * radius * scale_i}


# -------------------------------------------------------------------------------- histories

def read_snapshots(theta, method: Method = DEFAULT) -> np.ndarray:
    """Mask of the snapshots (angular displacements Ωt, rad) that `method` reads."""
    theta = np.asarray(theta, dtype=float)
    keep = (theta >= method.passage[0]) & (theta < method.passage[1])
    if not method.with_t0:
        keep &= theta > 0
    return keep


def inertial_history(run, method: Method = DEFAULT, x_in_R: float = SLAB_X,
                     layers_in_R=LAYER_Y):
    """Ωt ("theta") and, per layer, the fields and I, J, J' at each snapshot that `method`
    reads, of a run (vanedem_data.RunData): dict of [K, L] arrays ("theta": [K])."""
    snaps = run.snapshots
    R, omega = run.radius, run.omega
    x0, layers = x_in_R * R, np.asarray(layers_in_R) * R
    theta = omega * snaps["time"]
    rows = []
    for k in np.nonzero(read_snapshots(theta, method))[0]:
        active = snaps["left_vane"][k] == 0
        fields = slab_fields(snaps["position"][k], snaps["velocity"][k], active, x0, layers, R,
                             method)
        fields.update(inertial_numbers(fields, x0, layers, omega, R))
        rows.append(fields)
    keys = ("h", "Vx", "dVx_dx", "dVx_dy", "dVy_dy", "I", "J", "Jp")
    history = {key: np.array([r[key] for r in rows]).reshape(len(rows), len(layers))
               for key in keys}
    if method.absolute_I:
        history["I"] = np.abs(history["I"])
    history["theta"] = theta[read_snapshots(theta, method)]
    return history


def ensemble_inertial(runs, method: Method = DEFAULT):
    """Inertial histories of several (Run, RunData) pairs (the packings), cut to their common
    length and stacked: dict of [runs, K, L] arrays ("theta": [runs, K])."""
    histories = [inertial_history(d, method) for _, d in runs]
    K = min(len(h["theta"]) for h in histories)
    return {key: np.array([h[key][:K] for h in histories]) for key in histories[0]}


def finite_mean(values, axis=0):
    """Mean of the finite values along `axis`; NaN where there is none (no warning)."""
    values = np.asarray(values, dtype=float)
    finite = np.isfinite(values)
    count = finite.sum(axis=axis)
    total = np.where(finite, values, 0).sum(axis=axis)
    return np.where(count > 0, total / np.maximum(count, 1), np.nan)


def traction_shear_ratio(ensemble):
    """Per snapshot of an ensemble_inertial dict: (∂Vx/∂x)/(∂Vx/∂y), ∂Vx/∂x and ∂Vx/∂y (1/s),
    each rate averaged over the packings and then over the layers ([K] arrays)."""
    traction = finite_mean(finite_mean(ensemble["dVx_dx"], axis=0), axis=1)
    shear = finite_mean(finite_mean(ensemble["dVx_dy"], axis=0), axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return traction / shear, traction, shear
