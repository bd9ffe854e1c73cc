"""Paths, the run files of docs/output-format.md, and the measurements drawn from them.

Everything here is SI. The vane frame: x radial along the vane, y normal to it on the side it
pushes, z vertical (SPEC §1). A run file holds root attributes (the resolved parameters, named
"section.key"), /series (time series) and optionally /snapshots (beads).
"""
from __future__ import annotations

import os
from functools import cached_property
from pathlib import Path

import h5py
import numpy as np

import sweeps
from catalog import FIGURES

REPO = Path(__file__).resolve().parent.parent


# ------------------------------------------------------------------------------------ paths

def runs_root() -> Path:
    """Directory of the run files (build/runs, or $VANEDEM_RUNS for tests)."""
    return Path(os.environ.get("VANEDEM_RUNS", REPO / sweeps.RUNS_DIR))


def out_dir() -> Path:
    """Directory of the figures and the report (figures/out, or $VANEDEM_FIGURES_OUT)."""
    path = Path(os.environ.get("VANEDEM_FIGURES_OUT", REPO / "figures" / "out"))
    path.mkdir(parents=True, exist_ok=True)
    return path


def run_path(run: sweeps.Run) -> Path:
    return runs_root() / run.experiment / f"{run.id}.h5"


def figure_runs(figure: str) -> list[tuple[sweeps.Run, "RunData"]]:
    """The runs figure `figure` draws (catalog.FIGURES), each with its data."""
    use = FIGURES[figure]
    chosen = sweeps.select(sweeps.runs(use.experiment), use.where)
    missing = [str(run_path(r)) for r in chosen if not run_path(r).exists()]
    if missing:
        raise SystemExit(f"{figure}: missing run files (make {figure} runs them): {missing[:3]}")
    return [(r, RunData(run_path(r))) for r in chosen]


# -------------------------------------------------------------------------------- run files

class Series(dict):
    """The /series datasets of a run file; a missing one raises MissingSeries naming it (a run
    of another code, e.g. LAMMPS through `vanedem import lammps`, lacks what that code cannot
    give: docs/lammps.md)."""

    def __init__(self, path, engine, datasets):
        super().__init__(datasets)
        self.path, self.engine = path, engine

    def __missing__(self, name):
        why = (f"{self.engine} cannot give it (docs/lammps.md)" if self.engine != "vanedem"
               else "the run was made by an engine older than that series; remake it")
        raise MissingSeries(f"{self.path}: no /series/{name}: {why}")


class RunData:
    """One run file, read lazily."""

    def __init__(self, path):
        self.path = Path(path)
        with h5py.File(self.path, "r") as f:
            self.attrs = {k: _plain(v) for k, v in f.attrs.items()}
            self.series = Series(self.path, self.engine, {k: f["series"][k][()] for k in f["series"]})
            self.has_snapshots = "snapshots" in f

    @property
    def engine(self) -> str:
        """Whose run it is: "vanedem", or the other code's root attribute `engine`
        (e.g. "lammps 29 Sep 2021 - Update 2")."""
        return str(self.attrs.get("engine", "vanedem"))

    def __getitem__(self, key):
        return self.attrs[key]

    @property
    def radius(self) -> float:
        return float(self.attrs["particles.radius"])

    @property
    def omega(self) -> float:
        return float(self.attrs["omega"])

    @cached_property
    def snapshots(self) -> dict:
        if not self.has_snapshots:
            raise ValueError(f"{self.path}: no snapshots (output.snapshot_interval = 0)")
        with h5py.File(self.path, "r") as f:
            return {k: f["snapshots"][k][()] for k in f["snapshots"]}

    def snapshot_index(self, time: float) -> int:
        """Index of the snapshot nearest to `time`."""
        return int(np.argmin(np.abs(self.snapshots["time"] - time)))


def _plain(value):
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.ndarray) and value.shape == ():
        return value.item()
    if isinstance(value, np.generic):
        return value.item()
    return value


# ----------------------------------------------------------------- friction at the wall (Eq. 7)

def mu_eff(sum_T, sum_N, weights=None) -> float:
    """Force-weighted effective friction Σ|T| / ΣN (Eq. 7); NaN when ΣN = 0. `weights` (the
    steps of each row, see row_steps) turn interval means into sums over the time steps."""
    w = np.ones(np.shape(sum_N)) if weights is None else np.asarray(weights, dtype=float)
    total_N = float(np.nansum(w * np.asarray(sum_N, dtype=float)))
    if not total_N > 0:
        return float("nan")
    return float(np.nansum(w * np.asarray(sum_T, dtype=float))) / total_N


def row_steps(run: RunData) -> np.ndarray:
    """Number of samples (time steps) each series row averages over: 1 for the row at t = 0 (the
    state at t = 0, which the engine's run means count too), then round(Δt / dt) (the same for
    every row but possibly the last, partial one). With these weights the rows' sums are the
    engine's run sums (test_output_layout checks it against mu_eff_mean, net_friction_mean)."""
    time = np.asarray(run.series["time"], dtype=float)
    steps = np.ones(time.shape)
    steps[1:] = np.rint(np.diff(time) / float(run.attrs["run.dt_resolved"]))
    return steps


def run_mu_eff(run: RunData) -> float:
    """Mean effective friction of a run, Σ_t Σ|T| / Σ_t ΣN (SPEC Eq. 7): the engine's
    mu_eff_mean."""
    return float(run.attrs["mu_eff_mean"])


# The vector sum of the tangential forces (docs/output-format.md): its vane-frame components.
NET_FRICTION_KEYS = ("probe_sum_Tx", "probe_sum_Tz")


class MissingSeries(KeyError):
    """A run file lacks a series dataset that a measurement needs."""

    def __str__(self):
        return str(self.args[0])


def has_net_friction(run: RunData, run_mean: bool = True) -> bool:
    """True when the run file holds the vector sum of T (engines from 12 December on) and, with
    run_mean, its run mean net_friction_mean (engines from issue 14 on)."""
    return (all(k in run.series for k in NET_FRICTION_KEYS)
            and (not run_mean or "net_friction_mean" in run.attrs))


def _require_net_friction(run: RunData, run_mean: bool = True) -> None:
    if not has_net_friction(run, run_mean):
        raise MissingSeries(
            f"{run.path}: no /series/probe_sum_Tx and probe_sum_Tz or no net_friction_mean (the "
            "vector sum of the tangential forces): the run was made by an engine older than that output; "
            "`make figures` (or `make <figure>`) remakes it")


def net_friction(sum_Tx, sum_Tz, sum_N, weights=None) -> float:
    """Net friction |ΣT⃗| / ΣN: the magnitude of the vector sum of the tangential forces over
    the rows (interval means of the per-step sums, weighted by `weights`) over the sum of the
    normal forces; NaN when ΣN = 0. At most Σ|T| / ΣN, equal when every T points the same way."""
    w = np.ones(np.shape(sum_N)) if weights is None else np.asarray(weights, dtype=float)
    total_N = float(np.nansum(w * np.asarray(sum_N, dtype=float)))
    if not total_N > 0:
        return float("nan")
    tx = float(np.nansum(w * np.asarray(sum_Tx, dtype=float)))
    tz = float(np.nansum(w * np.asarray(sum_Tz, dtype=float)))
    return float(np.hypot(tx, tz)) / total_N


def run_net_friction(run: RunData) -> float:
    """Net friction of a run, |Σ_t ΣT⃗| / Σ_t ΣN over the probe's pressing bead-vane contacts:
    the engine's net_friction_mean. Raises MissingSeries for a run file without it."""
    _require_net_friction(run)
    return float(run.attrs["net_friction_mean"])


def _blocks(values, block: int, weights=None):
    """Sums of `values` (× weights) over consecutive blocks of `block` rows (the tail dropped)."""
    n = len(values) // block * block
    v = np.nan_to_num(np.asarray(values, dtype=float)[:n])
    if weights is not None:
        v = v * np.asarray(weights, dtype=float)[:n]
    return v.reshape(-1, block).sum(axis=1)


def _populated(contacts, block: int, min_share: float):
    n = len(contacts) // block * block
    mean = np.asarray(contacts, dtype=float)[:n].reshape(-1, block).mean(axis=1)
    return mean >= max(min_share * np.nanmax(mean), 1e-12) if n else mean > 0


def _ratio(num, den):
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(den > 0, num / np.where(den > 0, den, 1), np.nan)


def mu_eff_series(run: RunData, block: int = 10, min_share: float = 0.25):
    """μeff(t) in blocks of `block` series rows (Σ|T|/ΣN over the block, rows weighted by their
    steps), and a mask of the blocks where the probe is populated (mean contact count >=
    min_share × its peak)."""
    s = run.series
    w = row_steps(run)
    n = len(s["time"]) // block * block
    time = s["time"][:n].reshape(-1, block).mean(axis=1)
    mu = _ratio(_blocks(s["probe_sum_T"], block, w), _blocks(s["probe_sum_N"], block, w))
    return time, mu, _populated(s["probe_contacts"], block, min_share)


def net_friction_series(run: RunData, block: int = 10, min_share: float = 0.25):
    """Net friction |ΣT⃗|/ΣN(t) in the blocks of mu_eff_series (the vector sum over the block's
    rows), with the same populated mask. Raises MissingSeries without the vector sum."""
    _require_net_friction(run, run_mean=False)
    s = run.series
    w = row_steps(run)
    n = len(s["time"]) // block * block
    time = s["time"][:n].reshape(-1, block).mean(axis=1)
    T = np.hypot(_blocks(s["probe_sum_Tx"], block, w), _blocks(s["probe_sum_Tz"], block, w))
    net = _ratio(T, _blocks(s["probe_sum_N"], block, w))
    return time, net, _populated(s["probe_contacts"], block, min_share)


FAST_WINDOW = 5   # blocks of the moving mean that the fast fluctuations are measured from


def relative_fluctuation(mu, populated) -> tuple[float, float, float]:
    """Fluctuations of μeff(t) over the populated blocks, relative to their mean:
    (std, largest |μ − mean|, std of the fast part μ − its moving mean over FAST_WINDOW blocks).
    The first two include the slow drift of μeff(t) during the passage of the flow."""
    values = mu[populated & np.isfinite(mu)]
    if values.size < FAST_WINDOW + 2:
        return float("nan"), float("nan"), float("nan")
    mean = values.mean()
    trend = np.convolve(values, np.ones(FAST_WINDOW) / FAST_WINDOW, mode="valid")
    half = FAST_WINDOW // 2
    fast = values[half:half + trend.size] - trend
    return (float(values.std() / mean), float(np.abs(values - mean).max() / mean),
            float(fast.std() / mean))


# ------------------------------------------------------------------ sliding and spin (Eq. 8)

def spin_velocity(wz, omega, radius):
    """The paper's Rθ̇ = −R ω'_z: equal to ẋ when the bead rolls without sliding."""
    return -radius * (wz - omega)


def run_sliding_ratio(run: RunData) -> float:
    """Mean sliding ratio of a run (Eq. 8, over the (step, bead) pairs in the probe): the
    engine's sliding_ratio_mean."""
    return float(run.attrs["sliding_ratio_mean"])


# ---------------------------------------------------------------------- energies (fig. 12)

def value_at_mean_x(run: RunData, name: str, x_target: float) -> float:
    """Series `name` interpolated at the time the beads' mean radial position reaches x_target;
    NaN if it never does."""
    s = run.series
    x = s["x_mean"]
    above = np.nonzero(x >= x_target)[0]
    if above.size == 0:
        return float("nan")
    k = above[0]
    if k == 0:
        return float(s[name][0])
    w = (x_target - x[k - 1]) / (x[k] - x[k - 1])
    return float((1 - w) * s[name][k - 1] + w * s[name][k])


# ------------------------------------------------------------- sliding bead-bead contacts

def sliding_share_per_bin(run: RunData):
    """Share of bead-bead contacts at the Coulomb limit, cumulated over the run, per radial bin
    (NaN where a bin saw no contact)."""
    contacts = run.series["pp_contacts"].sum(axis=0).astype(float)
    sliding = run.series["pp_sliding"].sum(axis=0).astype(float)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(contacts > 0, sliding / np.where(contacts > 0, contacts, 1), np.nan)


# ------------------------------------------------------------------------------- ensembles

def ensemble(runs, keys, measure) -> dict:
    """Group (Run, RunData) pairs by the values of `keys` in their overrides; each group maps to
    the list of measure(data) over its runs (the packings, particles.seed)."""
    groups: dict = {}
    for run, data in runs:
        label = tuple(run.value(k) for k in keys)
        groups.setdefault(label, []).append(measure(data))
    return dict(sorted(groups.items()))


# ------------------------------------------------------------ spins near the vane (figs 6, 7)

SPIN_WINDOW = (0.3, 2.5)   # Ωt range (rad) of the dense flow along the vane, where spins are read


def layer_index(y, radius):
    """Layer of a bead from the vane: 0 for y < 2R (touching the vane), 1 for 2R <= y < 4R, …"""
    return np.floor(np.asarray(y) / (2 * radius)).astype(int)


def spin_tracks(run: RunData, window=SPIN_WINDOW):
    """Per-bead series in the window: time [K'], Rθ̇, ẋ and layer index [K', N], and a mask of
    beads still on the vane."""
    s = run.snapshots
    theta = run.omega * s["time"]
    keep = (theta >= window[0]) & (theta <= window[1])
    R, omega = run.radius, run.omega
    return {
        "time": s["time"][keep],
        "spin": spin_velocity(s["spin"][keep, :, 2], omega, R),
        "vx": s["velocity"][keep, :, 0],
        "layer": layer_index(s["position"][keep, :, 1], R),
        "on_vane": s["on_vane"][keep] == 1,
        "active": s["left_vane"][keep] == 0,
    }


def spin_groups(run: RunData, window=SPIN_WINDOW, approach: int = 4):
    """The two groups of fig. 6 (SPEC §6 C10):
    first layer: beads touching the vane in at least 80 % of the window's snapshots;
    changing layer: beads seen in layer >= 1 and later touching the vane (layer 0).
    Returns dict with the bead ids of both groups, the mean Rθ̇ of the first-layer beads while
    they touch the vane, and the mean Rθ̇ of the changing beads over the `approach` snapshots
    before they reach the vane (while still in layer >= 1)."""
    tr = spin_tracks(run, window)
    on, layer, spin = tr["on_vane"] & tr["active"], tr["layer"], tr["spin"]
    K = len(tr["time"])
    first = np.nonzero(on.sum(axis=0) >= 0.8 * K)[0] if K else np.array([], int)
    changing, arrival, approach_values = [], [], []
    for bead in range(spin.shape[1]):
        above = np.nonzero((layer[:, bead] >= 1) & tr["active"][:, bead])[0]
        if above.size == 0:
            continue
        later_on = np.nonzero(on[above[0]:, bead])[0]
        if later_on.size == 0:
            continue
        k_arrive = above[0] + later_on[0]
        before = [k for k in range(max(0, k_arrive - approach), k_arrive) if layer[k, bead] >= 1]
        if not before:
            continue
        changing.append(bead)
        arrival.append(k_arrive)
        approach_values.extend(spin[before, bead])
    first_values = spin[:, first][on[:, first]] if first.size else np.array([])
    return {
        "tracks": tr,
        "first": first,
        "changing": np.array(changing, dtype=int),
        "arrival": np.array(arrival, dtype=int),
        "first_mean_spin": float(np.mean(first_values)) if first_values.size else float("nan"),
        "changing_mean_spin": float(np.mean(approach_values)) if approach_values else float("nan"),
    }


def spin_profile(run: RunData, layers: int = 5, window=SPIN_WINDOW):
    """Mean Rθ̇ and ẋ per layer (0 … layers−1) over the beads on the vane's span in the window,
    with the standard errors of the means: dict of [layers] arrays."""
    tr = spin_tracks(run, window)
    out = {k: np.full(layers, np.nan) for k in ("spin", "spin_err", "vx", "vx_err", "count")}
    for i in range(layers):
        sel = tr["active"] & (tr["layer"] == i)
        n = int(sel.sum())
        out["count"][i] = n
        if n < 2:
            continue
        for key, values in (("spin", tr["spin"][sel]), ("vx", tr["vx"][sel])):
            out[key][i] = values.mean()
            out[key + "_err"][i] = values.std(ddof=1) / np.sqrt(n)
    return out
