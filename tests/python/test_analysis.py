"""The analysis code on synthetic data with known answers."""
import math

import numpy as np
import pytest

import stats
import vanedem_data as vd

R = 0.003
OMEGA = 500 * 2 * math.pi / 60


def test_mu_eff_is_force_weighted():
    T = np.array([0.0, 1.0, 3.0, 0.5])
    N = np.array([0.0, 10.0, 10.0, 5.0])
    assert vd.mu_eff(T, N) == pytest.approx((1.0 + 3.0 + 0.5) / (10.0 + 10.0 + 5.0))
    assert math.isnan(vd.mu_eff([0.0], [0.0]))


def test_spin_velocity_of_a_rolling_bead():
    # Rθ̇ = −R(ω_z − Ω) (SPEC §4, Eq. 8) equals ẋ for a bead rolling without sliding. (Rs itself
    # is the engine's, sliding_ratio_mean and probe_sliding_ratio: tests/cpp/test_probe.cpp.)
    vx = 1.0
    rolling = OMEGA - vx / R
    assert vd.spin_velocity(rolling, OMEGA, R) == pytest.approx(vx)


def test_mean_ci_uses_student_t():
    values = [0.30, 0.32, 0.34]
    mean, half, n = stats.mean_ci(values)
    sd = math.sqrt(((0.02) ** 2 + 0 + (0.02) ** 2) / 2)
    assert n == 3 and mean == pytest.approx(0.32)
    assert half == pytest.approx(4.303 * sd / math.sqrt(3))   # t_{0.975, 2} = 4.303


def test_knee_fit_recovers_a_knee():
    mu = np.repeat([0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.6, 0.8], 3)
    truth = np.minimum(mu, 0.27)
    noise = np.random.default_rng(1).normal(0, 0.003, mu.size)
    fit = stats.knee_fit(mu, truth + noise)
    assert fit.knee == pytest.approx(0.27, abs=0.015)
    assert fit.plateau == pytest.approx(0.27, abs=0.01)
    assert fit.slope_below == pytest.approx(1.0, abs=0.05)
    assert fit.slope_above == pytest.approx(0.0, abs=0.03)
    boot = stats.bootstrap_knee(mu, truth + noise, samples=100)
    lo, hi = stats.interval([b.knee for b in boot])
    assert lo <= fit.knee <= hi and hi - lo < 0.03 and abs(lo - 0.27) < 0.015


def test_value_at_mean_x_interpolates(tmp_path):
    import synthetic
    path = tmp_path / "r.h5"
    synthetic.write_run(path, {"output.snapshot_interval": 0})
    data = vd.RunData(path)
    x = data.series["x_mean"]
    k = np.nonzero(x >= 166 * R)[0][0]
    w = (166 * R - x[k - 1]) / (x[k] - x[k - 1])
    expected = (1 - w) * data.series["W_vane"][k - 1] + w * data.series["W_vane"][k]
    assert vd.value_at_mean_x(data, "W_vane", 166 * R) == pytest.approx(expected)


def test_sliding_share_per_bin(tmp_path):
    import h5py
    import synthetic
    path = tmp_path / "r.h5"
    synthetic.write_run(path, {"output.snapshot_interval": 0})
    with h5py.File(path, "r+") as f:
        del f["series/pp_contacts"], f["series/pp_sliding"]
        f["series/pp_contacts"] = np.array([[0, 4, 0], [10, 4, 0]], dtype=float)
        f["series/pp_sliding"] = np.array([[0, 1, 0], [5, 3, 0]], dtype=float)
    share = vd.sliding_share_per_bin(vd.RunData(path))
    np.testing.assert_allclose(share[:2], [5 / 10, 4 / 8])
    assert np.isnan(share[2])


# ------------------------------------------------ net friction |ΣT⃗|/ΣN against SPEC's Σ|T|/ΣN

def write_probe_series(path, steps, rows_at, dt=1e-3, net=True):
    """A run file holding only what the friction measures read: per-step lists of bead-vane
    contacts (Tx, Tz, N) turned into series rows as the engine does (interval means over the
    steps since the previous row, the row at t = 0 all zero)."""
    import h5py
    columns = {k: [0.0] for k in ("probe_sum_T", "probe_sum_N", "probe_sum_Tx", "probe_sum_Tz",
                                  "probe_contacts")}
    time, last = [0.0], 0
    for row_end in rows_at:
        interval = steps[last:row_end]
        sums = np.array([[sum(np.hypot(tx, tz) for tx, tz, _ in c), sum(n for _, _, n in c),
                          sum(tx for tx, _, _ in c), sum(tz for _, tz, _ in c), len(c)]
                         for c in interval])
        for key, value in zip(columns, sums.mean(axis=0)):
            columns[key].append(float(value))
        time.append(row_end * dt)
        last = row_end
    with h5py.File(path, "w") as f:
        f.attrs["run.dt_resolved"] = dt
        g = f.create_group("series")
        g["time"] = np.array(time)
        for key, values in columns.items():
            if net or key not in vd.NET_FRICTION_KEYS:
                g[key] = np.array(values)
    return vd.RunData(path)


# Five time steps of hand-made contacts (Tx, Tz, N), vane frame, in N; opposite directions.
STEPS = [
    [(+0.3, 0.0, 1.0), (-0.1, 0.0, 1.0)],
    [(+0.3, 0.0, 1.0), (0.0, +0.2, 2.0)],
    [(-0.2, 0.0, 1.0)],
    [(+0.1, -0.1, 1.0), (+0.1, +0.1, 1.0)],
    [(-0.3, 0.0, 2.0)],
]


def test_net_friction_of_opposite_forces_is_below_the_sum_of_magnitudes(tmp_path):
    # Rows after steps 3 and 5: 3 then 2 steps, so the rows must be weighted by their steps.
    data = write_probe_series(tmp_path / "r.h5", STEPS, rows_at=[3, 5])
    np.testing.assert_array_equal(vd.row_steps(data), [1, 3, 2])   # t = 0: one sample
    sum_N = 1 + 1 + 1 + 2 + 1 + 1 + 1 + 2                                  # 10 N
    sum_abs_T = 0.3 + 0.1 + 0.3 + 0.2 + 0.2 + 2 * math.sqrt(0.1**2 + 0.1**2) + 0.3
    net_T = math.hypot(0.3 - 0.1 + 0.3 + 0.0 - 0.2 + 0.1 + 0.1 - 0.3,      # Σ Tx = 0.2
                       0.2 - 0.1 + 0.1)                                      # Σ Tz = 0.2
    spec, net = sum_abs_T / sum_N, net_T / sum_N                  # 0.16828…, 0.028284…
    # the sums over the rows weighted by their steps (the engine's run means are checked
    # against the same sums of its own series in test_output_layout)
    s, w = data.series, vd.row_steps(data)
    got_spec = vd.mu_eff(s["probe_sum_T"], s["probe_sum_N"], w)
    got_net = vd.net_friction(s["probe_sum_Tx"], s["probe_sum_Tz"], s["probe_sum_N"], w)
    assert got_spec == pytest.approx(spec, rel=1e-12)
    assert got_net == pytest.approx(net, rel=1e-12)
    assert got_net < got_spec
    assert net == pytest.approx(math.sqrt(0.08) / 10) and spec == pytest.approx(
        (1.4 + math.sqrt(0.08)) / 10)
    # one block over the three rows (t = 0 and the two intervals) gives the same ratios
    _, mu_t, _ = vd.mu_eff_series(data, block=3)
    _, net_t, _ = vd.net_friction_series(data, block=3)
    assert mu_t[0] == pytest.approx(spec) and net_t[0] == pytest.approx(net)
    # the unweighted sum of the interval means would not be the run's ratio
    s = data.series
    assert vd.net_friction(s["probe_sum_Tx"], s["probe_sum_Tz"], s["probe_sum_N"]) \
        != pytest.approx(net)


def test_net_friction_equals_mu_eff_when_forces_are_aligned(tmp_path):
    aligned = [[(-0.2, 0.0, 1.0), (-0.6, 0.0, 2.0)], [(-0.1, 0.0, 0.5)]]
    data = write_probe_series(tmp_path / "r.h5", aligned, rows_at=[1, 2])
    s, w = data.series, vd.row_steps(data)
    net = vd.net_friction(s["probe_sum_Tx"], s["probe_sum_Tz"], s["probe_sum_N"], w)
    assert net == pytest.approx(vd.mu_eff(s["probe_sum_T"], s["probe_sum_N"], w))
    assert net == pytest.approx(0.9 / 3.5)


def test_net_friction_of_an_old_run_file_says_what_is_missing(tmp_path):
    data = write_probe_series(tmp_path / "old.h5", STEPS, rows_at=[3, 5], net=False)
    assert not vd.has_net_friction(data)
    with pytest.raises(vd.MissingSeries, match="probe_sum_Tx.*older than"):
        vd.run_net_friction(data)
    with pytest.raises(vd.MissingSeries, match="old.h5"):
        vd.net_friction_series(data)


# ------------------------------------------------------------------ the convergence study
def _study_values(fractions, law, packings=3, noise=0.0, seed=0):
    rng = np.random.default_rng(seed)
    offsets = np.array([0.01, -0.02, 0.005])[:packings]   # a packing's own level, at every dt
    return np.array([[law(h) + offsets[k] + noise * rng.standard_normal() for k in range(packings)]
                     for h in fractions])


def test_convergence_recovers_the_limit_and_the_error():
    """S(h) = S0 + C h^2 + (the packing's own level): the fit of a_k + C h^2 is exact for it, so
    the limits are S0 + the levels, the errors C h^2, and no first-order term is found."""
    import time_step
    fractions = np.array([0.08, 0.04, 0.02, 0.01, 0.005, 0.0025])
    S0, C = 0.45, -3.0
    values = _study_values(fractions, lambda h: S0 + C * h ** 2)
    c = time_step.converge(time_step.STATISTICS[0], 0.8, True, fractions, values)
    assert c.limit == pytest.approx(S0 + np.mean([0.01, -0.02, 0.005]), abs=1e-12)
    np.testing.assert_allclose(c.errors, C * fractions ** 2, rtol=1e-9, atol=1e-15)
    assert c.second_order[0] == pytest.approx(C, rel=1e-9)
    error, noise = c.error_at(0.02)
    assert error == pytest.approx(C * 0.02 ** 2 / c.limit, rel=1e-9)
    assert noise == pytest.approx(0.0, abs=1e-9)
    assert c.first_order[0] == pytest.approx(0.0, abs=1e-9)


def test_convergence_finds_a_first_order_term():
    """A scheme of first order, S(h) = S0 + B h with noise: the fit with B finds it, within its
    standard error."""
    import time_step
    fractions = np.array([0.08, 0.04, 0.02, 0.01, 0.005, 0.0025])
    B = -2.0   # the old scheme's mu_eff at mu = 0.8 drifted about so (docs/time-step.md)
    values = _study_values(fractions, lambda h: 0.45 + B * h, noise=0.002, seed=3)
    c = time_step.converge(time_step.STATISTICS[0], 0.8, True, fractions, values)
    b, se = c.first_order
    assert abs(b - B) < 3 * se
    assert abs(b) > 3 * se   # and it stands out of the noise


def test_convergence_tells_noise_from_an_error():
    """No time-step error, only the flow's noise, different at every dt: the fitted C h^2 at the
    default dt is within three standard errors of 0 (but by chance), and few steps' errors stand
    above twice their standard error."""
    import time_step
    fractions = np.array([0.08, 0.04, 0.02, 0.01, 0.005, 0.0025])
    within, resolved = 0, 0
    for seed in range(20):
        values = _study_values(fractions, lambda h: 0.45, noise=0.003, seed=seed)
        c = time_step.converge(time_step.STATISTICS[0], 0.8, True, fractions, values)
        error, noise = c.error_at(0.02)
        within += abs(error) < 3 * noise
        resolved += int(c.resolved.sum())
    assert within >= 18
    # with 3 packings, |mean| > 2 s.e. has a chance of about 18 % (Student t, 2 dof) per step
    assert resolved < 0.35 * 20 * 6


def test_ledger_statistic_is_the_residual_itself():
    """An error statistic (the ledger residual): its limit is 0 and its order the slope of the
    values themselves."""
    import time_step
    fractions = np.array([0.08, 0.04, 0.02, 0.01, 0.005, 0.0025])
    values = np.array([[7e-3 * h ** 2] * 3 for h in fractions])
    c = time_step.converge(time_step.STATISTICS[-1], 0.3, False, fractions, values)
    assert c.limit == 0.0
    assert c.order == pytest.approx(2.0, abs=1e-9)


def test_the_study_leaves_out_what_another_codes_runs_cannot_give():
    """LAMMPS' runs give no energy ledger (docs/lammps.md): the time-step study of them leaves the
    ledger out and keeps the probe's statistics; a vanedem run without the ledger's series is an
    error, named."""
    import time_step

    class Run:   # what the study reads of a run file: whose run it is, and its series
        def __init__(self, engine):
            self.engine = engine
            self.series = vd.Series("run.h5", engine, {"E_trans": np.zeros(3)})

    ledger = time_step.STATISTICS[-1]
    probe = time_step.Statistic("a probe statistic", lambda data: 0.3, False, True)
    lammps = [(None, Run("lammps 29 Sep 2021 - Update 2")) for _ in range(2)]
    assert not time_step.available(ledger, lammps)
    assert time_step.available(probe, lammps)
    with pytest.raises(vd.MissingSeries, match="W_vane"):
        time_step.available(ledger, lammps + [(None, Run("vanedem"))])
