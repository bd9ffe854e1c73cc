"""The claim checks on synthetic runs built to follow the paper's fig. 8: μeff = min(μ, 0.3)
with rotations free, = μ blocked (tests/python/synthetic.py), so C1 and C2 must hold, and the
knee and the plateau must come out where they were put; likewise the net friction |ΣT⃗|/ΣN,
0.985 μeff there. C9 and the ratio's dependence on Ω on the wall-slip slab of synthetic.py,
read at every choice of the coarse-graining."""
import math

import pytest

import claims
import coarse_graining as cg
import readings
import sweeps
import vanedem_data as vd


@pytest.fixture()
def fig08_runs(synthetic_runs, monkeypatch):
    monkeypatch.setenv("VANEDEM_RUNS", str(synthetic_runs))
    return vd.figure_runs("fig08")


def test_c1_finds_the_knee_put_in(fig08_runs):
    v = claims.check_c1(fig08_runs)
    assert v.holds, v.parts
    assert v.numbers.knee == pytest.approx(0.3, abs=0.03)
    assert v.numbers.plateau == pytest.approx(0.3, abs=0.02)


def test_c2_blocked_follows_mu(fig08_runs):
    assert claims.check_c2(fig08_runs).holds


def test_c1_fails_without_saturation(fig08_runs):
    # the blocked runs relabelled as free: μeff = μ everywhere, no saturation
    relabelled = [(sweeps.Run(r.experiment, tuple((k, True if k == "run.rotations" else v)
                                                  for k, v in r.overrides)), d)
                  for r, d in fig08_runs if r.value("run.rotations") is False]
    v = claims.check_c1(relabelled)
    # no saturation: the slope above the knee stays near 1 (the check asks it below 0.2)
    assert not v.holds and v.numbers.slope_above > 0.2


def test_net_saturation_finds_the_knee_put_in(fig08_runs):
    # synthetic: ΣT⃗ = (−0.98, −0.1) Σ|T|, so the net friction is 0.985 min(μ, 0.3)
    v = claims.check_net_saturation(fig08_runs)
    assert v.holds, v.parts
    assert v.numbers.knee == pytest.approx(0.3, abs=0.03)
    assert v.numbers.plateau == pytest.approx(0.985 * 0.3, abs=0.02)
    for ratio, _ in v.numbers.share_free.values():
        assert ratio == pytest.approx(math.hypot(0.98, 0.1))


def test_readings_of_c1_and_c4_give_both_sums(fig08_runs):
    # the blocked runs relabelled as free: SPEC's C1 fails, so the readings are written
    relabelled = [(sweeps.Run(r.experiment, tuple((k, True if k == "run.rotations" else v)
                                                  for k, v in r.overrides)), d)
                  for r, d in fig08_runs if r.value("run.rotations") is False]
    c1, net = claims.check_c1(relabelled), claims.check_net_saturation(relabelled)
    text = readings.reading("C1", c1, net)
    assert "Σ|T|/ΣN" in text and "|ΣT⃗|/ΣN" in text and f"{net.numbers.knee:.3f}" in text
    assert "not in these run files" in readings.reading("C1", c1, None)
    c4 = claims.check_c4(relabelled)
    if not c4.holds:
        assert "net friction" in readings.reading("C4", c4, net)


def test_net_friction_needs_the_vector_sum(tmp_path):
    import synthetic
    path = tmp_path / "old.h5"
    synthetic.write_run(path, {"output.snapshot_interval": 0}, net_friction=False)
    data = vd.RunData(path)
    run = sweeps.Run("fig08", (("contact.mu_wall", 0.4), ("run.rotations", True),
                               ("particles.seed", 1)))
    with pytest.raises(vd.MissingSeries, match="probe_sum_Tx"):
        claims.check_net_saturation([(run, data)])


# ------------------------------------------- C9 at every choice, on the wall-slip slab of synthetic

def wall_slip_runs(tmp_path, fields_by_rpm):
    """fig03-like (Run, RunData) pairs: one synthetic.WallSlipField per rotation rate, its
    snapshots at Ωt = 0 (at rest in the lab frame), 0.6 … 2.4 rad."""
    import synthetic
    pairs = []
    for rpm, field in fields_by_rpm.items():
        path = tmp_path / f"rpm={rpm}.h5"
        synthetic.write_wall_slip_run(path, field, (0.0, 0.6, 1.2, 1.8, 2.4), rpm * math.pi / 30)
        run = sweeps.Run("fig03", (("particles.seed", 1), ("vane.rpm", rpm)))
        pairs.append((run, vd.RunData(path)))
    return pairs


def test_c9_holds_when_every_choice_gives_a_ratio_above_5(tmp_path):
    # no slip: the field is linear, every estimate gives ∂Vx/∂x / ∂Vx/∂y = 45 / 6 = 7.5 (and 0
    # at t = 0, one snapshot in five, which the median passes over)
    import synthetic
    field = synthetic.WallSlipField(slip=0.0)
    runs = wall_slip_runs(tmp_path, {500: field, 700: field})
    v = claims.check_c9(runs)
    assert v.holds, v.numbers
    assert len(v.numbers.above_at) == 18
    for rpm in (500, 700):
        lo, hi = v.numbers.ratio_range[rpm]
        assert lo == pytest.approx(7.5, rel=1e-9) and hi == pytest.approx(7.5, rel=1e-9)
    flat = claims.check_ratio_flat_in_omega(runs)
    assert flat.holds and flat.numbers.growth_range == pytest.approx((1, 1))


def test_c9_fails_when_the_slip_brings_some_choice_under_5(tmp_path):
    # the default slip: from ±1.75 R on the window around y = R holds the wall layer and the
    # next and takes the slip for shear, so the layers' mean ∂Vx/∂y brings the ratio under 5
    # (with ±2 R, 45 / 10.07 = 4.47: test_coarse_graining gives the formula); the ±1.5 R
    # window there holds the wall layer alone (no gradient) and the one plane spreads the slip
    # over the depth (45 / 6.98 = 6.45): those 6 choices stay above 5
    import synthetic
    field = synthetic.WallSlipField()
    v = claims.check_c9(wall_slip_runs(tmp_path, {500: field, 700: field}))
    above = v.numbers.above_at
    assert not v.holds
    assert sorted(above) == sorted(m.label for m in cg.ratio_methods()
                                   if m.window == 1.5 or m.gradient == cg.DEPTH)


def test_a_ratio_that_grows_with_omega_at_every_choice_is_caught(tmp_path):
    import synthetic
    runs = wall_slip_runs(tmp_path, {500: synthetic.WallSlipField(),
                                     700: synthetic.WallSlipField(dvx_dx=1.2 * 45.0)})
    v = claims.check_ratio_flat_in_omega(runs)
    assert not v.holds
    assert v.numbers.growth_range == \
        pytest.approx((1.2, 1.2), rel=1e-9)


def test_a_ratio_that_grows_with_omega_at_some_choices_is_caught(tmp_path):
    # no slip at 700 rpm: the choices whose fits take in the wall layer see the ratio grow
    # (the one plane's from 45 / 6.98 to 45 / 6), the ±1.5 R windows (the one around y = R
    # holds the wall layer alone, the others are clear of it) see 45 / 6 at both rates
    import synthetic
    runs = wall_slip_runs(tmp_path, {500: synthetic.WallSlipField(),
                                     700: synthetic.WallSlipField(slip=0.0)})
    v = claims.check_ratio_flat_in_omega(runs)
    assert not v.holds
    growth = v.numbers.growth
    for method in cg.ratio_methods():
        ratio, lowest, _ = growth[method.label]
        if method.window == 1.5:
            assert ratio == pytest.approx(1, rel=1e-9), method.label
        else:
            assert lowest > 1.0, method.label   # grows beyond the (here nil) noise
