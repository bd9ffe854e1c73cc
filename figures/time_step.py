"""The time-step error of the headline numbers, from the runs of experiments/convergence.toml
(docs/time-step.md): each statistic at every dt, its dt -> 0 limit by Richardson extrapolation,
its error at the default dt with the run-to-run noise of the packings, and its order of
convergence where the error stands above that noise.

The flow is chaotic from its first milliseconds: runs of one packing at two time steps part ways,
and a statistic of a run is its dt -> 0 value plus a time-step error plus a noise of the flow
that does not fall with dt. The error is estimated packing by packing (the packings are the
same at every dt), and its mean over the packings is told from zero only where it exceeds twice
its standard error.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

import vanedem_data as vd

EXPERIMENT = "convergence"
DEFAULT_DT_FRACTION = 0.02  # dt = tc/50 (experiments/paper.toml)
ASSUMED_ORDER = 2  # of the Richardson extrapolation: the scheme's (contact_law.hpp)


def ledger_residual(run: vd.RunData) -> float:
    """Largest |W - (dE_trans + dE_rot + E_elastic + E_friction + E_damping)| over the rows,
    relative to the vane's work at the end (SPEC §4's ledger)."""
    s = run.series
    work = s["W_vane"] + s["W_disc"] + s["W_gravity"]
    energy = (s["E_trans"] - s["E_trans"][0] + s["E_rot"] - s["E_rot"][0] + s["E_elastic"]
              + s["E_friction"] + s["E_damping"])
    return float(np.max(np.abs(work - energy)) / s["W_vane"][-1])


@dataclass(frozen=True)
class Statistic:
    name: str       # as the report writes it
    measure: object  # RunData -> float
    free_only: bool  # defined with rotations free only (Rs, the net friction)
    signed: bool     # an estimate with a dt -> 0 limit to find (False: an error itself, whose limit is 0)


STATISTICS = [
    Statistic("μeff (pressing contacts)", vd.run_mu_eff, False, True),
    Statistic("net friction |ΣT|/ΣN", vd.run_net_friction, True, True),
    Statistic("sliding ratio Rs", vd.run_sliding_ratio, True, True),
    Statistic("ledger residual / W", ledger_residual, False, False),
]


@dataclass
class Convergence:
    """One statistic in one case (μ, rotations) over the time steps."""
    statistic: str
    mu: float
    rotations: bool
    dt_fractions: np.ndarray  # dt / tc, decreasing
    values: np.ndarray        # [dt, packing]
    limit: float              # dt -> 0, mean over the packings (0 for an error statistic)
    errors: np.ndarray        # [dt]: mean over the packings of value - limit (packing by packing)
    noise: np.ndarray         # [dt]: standard error of that mean
    order: float              # least-squares order over the errors resolved above the noise; NaN if < 2
    resolved: np.ndarray      # [dt] bool: |error| > 2 noise (for an error statistic: > 0)

    @property
    def case(self) -> str:
        return f"μ = {self.mu:g}, rotations {'free' if self.rotations else 'blocked'}"

    def at(self, dt_fraction: float) -> int:
        return int(np.argmin(np.abs(self.dt_fractions - dt_fraction)))

    def relative_error_at_default(self) -> tuple[float, float]:
        """(error, 2 noise) at the default dt, relative to the limit (for an error statistic:
        the value itself and 0)."""
        k = self.at(DEFAULT_DT_FRACTION)
        if self.limit == 0.0:
            return float(self.errors[k]), 0.0
        return float(self.errors[k] / abs(self.limit)), float(2 * self.noise[k] / abs(self.limit))


def fitted_order(dt_fractions, errors, resolved) -> float:
    """Least-squares slope of log|error| against log dt over the resolved points; NaN if fewer
    than two."""
    keep = resolved & (np.abs(errors) > 0)
    if keep.sum() < 2:
        return math.nan
    slope, _ = np.polyfit(np.log(dt_fractions[keep]), np.log(np.abs(errors[keep])), 1)
    return float(slope)


def study(runs=None) -> list[Convergence]:
    """Every statistic in every case of the convergence runs."""
    runs = runs if runs is not None else vd.figure_runs(EXPERIMENT)
    out = []
    cases = sorted({(r.value("contact.mu_wall"), r.value("run.rotations")) for r, _ in runs})
    fractions = np.array(sorted({r.value("run.dt_fraction") for r, _ in runs}, reverse=True))
    seeds = sorted({r.value("particles.seed") for r, _ in runs})
    for stat in STATISTICS:
        for mu, rotations in cases:
            if stat.free_only and not rotations:
                continue
            values = np.full((len(fractions), len(seeds)), math.nan)
            for run, data in runs:
                if (run.value("contact.mu_wall"), run.value("run.rotations")) != (mu, rotations):
                    continue
                i = int(np.flatnonzero(fractions == run.value("run.dt_fraction"))[0])
                values[i, seeds.index(run.value("particles.seed"))] = stat.measure(data)
            out.append(converge(stat, mu, rotations, fractions, values))
    return out


def converge(stat: Statistic, mu, rotations, fractions, values) -> Convergence:
    """Limit, errors, noise and order of one statistic (values [dt, packing], dt decreasing)."""
    n = values.shape[1]
    if stat.signed:
        # Richardson from the two finest steps (a factor 2 apart), packing by packing
        finest, next_ = values[-1], values[-2]
        assert math.isclose(fractions[-2], 2 * fractions[-1])
        limit_per_packing = finest + (finest - next_) / (2 ** ASSUMED_ORDER - 1)
        deviations = values - limit_per_packing
        errors = deviations.mean(axis=1)
        noise = deviations.std(axis=1, ddof=1) / math.sqrt(n) if n > 1 else np.zeros(len(fractions))
        limit = float(limit_per_packing.mean())
        resolved = np.abs(errors) > 2 * noise
        resolved[-2:] = False  # the points the limit is made of
    else:
        errors = values.mean(axis=1)
        noise = values.std(axis=1, ddof=1) / math.sqrt(n) if n > 1 else np.zeros(len(fractions))
        limit = 0.0
        resolved = errors > 0
    return Convergence(stat.name, mu, rotations, fractions, values, limit, errors, noise,
                       fitted_order(fractions, errors, resolved), resolved)


def local_orders(c: Convergence) -> list[float]:
    """log2 of the ratio of the errors of consecutive steps (a factor 2 apart)."""
    return [math.log2(abs(a / b)) if a != 0 and b != 0 else math.nan
            for a, b in zip(c.errors[:-1], c.errors[1:])]


def dt_label(fraction: float) -> str:
    return f"tc/{1 / fraction:g}"

