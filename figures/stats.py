"""Ensemble statistics: means with 95 % intervals, and the piecewise-linear fit of fig. 8."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# Two-sided 95 % quantiles t_{0.975, df} of Student's t distribution, df = 1 … 10
# (any standard table, e.g. NIST/SEMATECH e-Handbook of Statistical Methods, 1.3.6.7.2).
_T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228]


def t975(df: int) -> float:
    if df < 1:
        return float("nan")
    if df <= len(_T975):
        return _T975[df - 1]
    z = 1.959964  # Cornish-Fisher expansion about the normal quantile, < 0.1 % off for df > 10
    return z + (z**3 + z) / (4 * df) + (5 * z**5 + 16 * z**3 + 3 * z) / (96 * df**2)


def mean_ci(values) -> tuple[float, float, int]:
    """Mean, half-width of its 95 % interval (Student t), and the number of finite values."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return float("nan"), float("nan"), 0
    if v.size == 1:
        return float(v[0]), float("nan"), 1
    return float(v.mean()), float(t975(v.size - 1) * v.std(ddof=1) / np.sqrt(v.size)), v.size


@dataclass
class KneeFit:
    """μeff = a + b μ for μ <= μ*, then a + b μ* + c (μ − μ*): continuous, two slopes."""
    knee: float
    intercept: float
    slope_below: float
    slope_above: float
    rms: float

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        return self.intercept + self.slope_below * np.minimum(x, self.knee) \
            + self.slope_above * np.maximum(x - self.knee, 0.0)

    @property
    def plateau(self) -> float:
        """Value of the fit at the knee (the saturation level when slope_above ≈ 0)."""
        return self.intercept + self.slope_below * self.knee


def knee_fit(x, y, knees=None) -> KneeFit:
    """Least-squares continuous two-segment line; the knee is searched on a fine grid between
    the second-smallest and second-largest x, the three coefficients solved for each knee."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    levels = np.unique(x)
    if levels.size < 4:
        raise ValueError("a knee fit needs at least four distinct x")
    if knees is None:
        knees = np.linspace(levels[1], levels[-2], 400)
    knees = np.asarray(knees, dtype=float)
    # one design matrix per knee, [knees, runs, 3], solved at once by the normal equations
    design = np.stack([np.ones((knees.size, x.size)), np.minimum(x, knees[:, None]),
                       np.maximum(x - knees[:, None], 0.0)], axis=2)
    gram = np.einsum("kni,knj->kij", design, design)
    rhs = np.einsum("kni,n->ki", design, y)
    coef = np.linalg.solve(gram, rhs[:, :, None])[:, :, 0]
    rms = np.sqrt(np.mean((np.einsum("kni,ki->kn", design, coef) - y) ** 2, axis=1))
    k = int(np.argmin(rms))
    return KneeFit(float(knees[k]), *map(float, coef[k]), float(rms[k]))


def bootstrap_knee(x, y, samples: int = 400, seed: int = 0):
    """Knee fits over bootstrap resamples of the ensemble: at every x, the runs are drawn with
    replacement among those of that x. Returns the list of fits."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    rng = np.random.default_rng(seed)
    by_x = [np.nonzero(x == level)[0] for level in np.unique(x)]
    fits = []
    for _ in range(samples):
        pick = np.concatenate([rng.choice(idx, size=idx.size, replace=True) for idx in by_x])
        try:
            fits.append(knee_fit(x[pick], y[pick]))
        except ValueError:
            pass
    return fits


def interval(values) -> tuple[float, float]:
    """Central 95 % range of bootstrap values."""
    v = np.asarray(values, dtype=float)
    return float(np.percentile(v, 2.5)), float(np.percentile(v, 97.5))
