"""The time-step error of the headline numbers, from the runs of experiments/convergence.toml
(docs/time-step.md): each statistic at every dt, its dt -> 0 limit, its error at the default dt
with the run-to-run noise of the packings, and whether a first-order term is left.

The flow is chaotic from its first milliseconds: runs of one packing at two time steps part ways,
and a statistic of a run is its dt -> 0 value plus a time-step error plus a noise of the flow
that does not fall with dt. The packings are the same at every dt, so each has its own limit:
the values S_k(h) of packing k at the steps h = dt/tc are fitted by least squares with

    S_k(h) = a_k + C h^2        (the scheme's order, engine/contact_law.hpp)

over all the steps at once: the error at the default dt, C h^2, is then known far better than
from any two steps (the coarse steps, where the error is largest, weigh the most), and its
standard error follows from the fit's residuals, which are the flow's noise. A first-order term
is looked for with S_k(h) = a_k + B h + C h^2: a scheme of first order shows as a B unlike 0.
The error at each step, for the figure, is the mean over the packings of S_k(h) - a_k.

The ledger's residual is an error itself (its limit is 0), of every run on its own: its order is
the least-squares slope of log residual against log h.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

import vanedem_data as vd

EXPERIMENT = "convergence"
DEFAULT_DT_FRACTION = 0.02  # dt = tc/50 (experiments/paper.toml)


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
    name: str        # as the report writes it
    measure: object  # RunData -> float
    free_only: bool  # defined with rotations free only (Rs, the net friction)
    signed: bool     # an estimate with a dt -> 0 limit to find (False: an error, whose limit is 0)


STATISTICS = [
    Statistic("μeff (pressing contacts)", vd.run_mu_eff, False, True),
    Statistic("net friction |ΣT|/ΣN", vd.run_net_friction, True, True),
    Statistic("sliding ratio Rs", vd.run_sliding_ratio, True, True),
    Statistic("ledger residual / W", ledger_residual, False, False),
]


@dataclass
class Fit:
    """Least-squares fit of S_k(h) = a_k + sum_j c_j h^p_j over packings k and steps h."""
    limits: np.ndarray  # [packing]: a_k
    coefficients: dict  # power p -> (c, standard error)
    noise: float        # standard deviation of the residuals (the flow's noise of one run)


def fit(fractions, values, powers) -> Fit:
    """values [step, packing]; the packings' own levels a_k and common coefficients of h^p."""
    steps, packings = values.shape
    rows, target = [], []
    for i in range(steps):
        for k in range(packings):
            if not math.isfinite(values[i, k]):
                continue
            level = [1.0 if k == q else 0.0 for q in range(packings)]
            rows.append(level + [fractions[i] ** p for p in powers])
            target.append(values[i, k])
    a, y = np.array(rows), np.array(target)
    solution, *_ = np.linalg.lstsq(a, y, rcond=None)
    dof = len(y) - a.shape[1]
    residual = y - a @ solution
    sigma = math.sqrt(float(residual @ residual) / dof) if dof > 0 else math.nan
    covariance = sigma ** 2 * np.linalg.pinv(a.T @ a)
    coefficients = {p: (float(solution[packings + j]), math.sqrt(covariance[packings + j, packings + j]))
                    for j, p in enumerate(powers)}
    return Fit(solution[:packings], coefficients, sigma)


@dataclass
class Convergence:
    """One statistic in one case (μ, rotations) over the time steps."""
    statistic: str
    mu: float
    rotations: bool
    dt_fractions: np.ndarray  # dt / tc, decreasing
    values: np.ndarray        # [step, packing]
    limit: float              # dt -> 0, mean over the packings of a_k (0 for an error statistic)
    errors: np.ndarray        # [step]: mean over the packings of S_k(h) - a_k (the residual itself
                              # for an error statistic)
    noise: np.ndarray         # [step]: standard error of that mean
    second_order: tuple = (math.nan, math.nan)  # C and its standard error (S_k = a_k + C h^2)
    first_order: tuple = (math.nan, math.nan)   # B and its standard error (a_k + B h + C h^2)
    order: float = math.nan   # error statistics only: slope of log residual against log h

    @property
    def case(self) -> str:
        return f"μ = {self.mu:g}, rotations {'free' if self.rotations else 'blocked'}"

    @property
    def resolved(self) -> np.ndarray:
        """[step]: the mean error stands above twice its standard error."""
        if self.limit == 0.0:
            return self.errors > 0
        return np.abs(self.errors) > 2 * self.noise

    def at(self, dt_fraction: float) -> int:
        return int(np.argmin(np.abs(self.dt_fractions - dt_fraction)))

    def error_at(self, dt_fraction: float) -> tuple[float, float]:
        """The fitted error C h^2 at a step, relative to the limit, and its standard error."""
        c, se = self.second_order
        scale = dt_fraction ** 2 / abs(self.limit)
        return c * scale, se * scale

    def first_order_at(self, dt_fraction: float) -> tuple[float, float]:
        """The first-order term B h at a step, relative to the limit, and its standard error."""
        b, se = self.first_order
        return b * dt_fraction / abs(self.limit), se * dt_fraction / abs(self.limit)


def study(runs=None) -> list[Convergence]:
    """Every statistic in every case of the convergence runs. Runs of another code (LAMMPS,
    docs/lammps.md) give no energy ledger: the statistics their runs cannot give are left out
    (available() says which are in); a vanedem run without a series is an error."""
    runs = runs if runs is not None else vd.figure_runs(EXPERIMENT)
    out = []
    cases = sorted({(r.value("contact.mu_wall"), r.value("run.rotations")) for r, _ in runs})
    fractions = np.array(sorted({r.value("run.dt_fraction") for r, _ in runs}, reverse=True))
    seeds = sorted({r.value("particles.seed") for r, _ in runs})
    for stat in STATISTICS:
        if not available(stat, runs):
            continue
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


def available(stat: Statistic, runs) -> bool:
    """Whether the runs give the statistic: False where a run of another code lacks a series it
    needs (vd.MissingSeries); a vanedem run lacking one raises it."""
    try:
        for _, data in runs:
            stat.measure(data)
        return True
    except vd.MissingSeries:
        if any(data.engine == "vanedem" for _, data in runs):
            raise
        return False


def _mean_and_error(deviations):
    """Mean over the packings (axis 1) and its standard error."""
    n = np.isfinite(deviations).sum(axis=1)
    mean = np.nanmean(deviations, axis=1)
    spread = np.nanstd(deviations, axis=1, ddof=1) if deviations.shape[1] > 1 else np.zeros(len(mean))
    return mean, spread / np.sqrt(np.maximum(n, 1))


def converge(stat: Statistic, mu, rotations, fractions, values) -> Convergence:
    """Limit, errors, noise, and the fitted terms of one statistic (values [step, packing])."""
    if not stat.signed:
        mean, error = _mean_and_error(values)
        keep = mean > 0
        order = (float(np.polyfit(np.log(fractions[keep]), np.log(mean[keep]), 1)[0])
                 if keep.sum() >= 2 else math.nan)
        return Convergence(stat.name, mu, rotations, fractions, values, 0.0, mean, error,
                           order=order)
    second = fit(fractions, values, [2])
    first = fit(fractions, values, [1, 2])
    mean, error = _mean_and_error(values - second.limits[np.newaxis, :])
    return Convergence(stat.name, mu, rotations, fractions, values, float(second.limits.mean()),
                       mean, error, second.coefficients[2], first.coefficients[1])


def largest_error(study, dt_fraction: float) -> float:
    """The largest relative error of a probe statistic (every one but the ledger) at a step,
    twice its standard error included: how far from its dt -> 0 limit any of them can be."""
    return max(abs(c.error_at(dt_fraction)[0]) + 2 * c.error_at(dt_fraction)[1]
               for c in study if c.limit != 0.0)


def local_orders(c: Convergence) -> list[float]:
    """log2 of the ratio of the errors of consecutive steps (a factor 2 apart)."""
    return [math.log2(abs(a / b)) if a != 0 and b != 0 else math.nan
            for a, b in zip(c.errors[:-1], c.errors[1:])]


def dt_label(fraction: float) -> str:
    return f"tc/{1 / fraction:g}"
