"""The claim checks on synthetic runs built to follow the paper's fig. 8: μeff = min(μ, 0.3)
with rotations free, = μ blocked (tests/python/synthetic.py), so C1 and C2 must hold, and the
knee and the plateau must come out where they were put; likewise the net friction |ΣT⃗|/ΣN,
0.985 μeff there."""
import math

import pytest

import claims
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
    assert v.numbers["μ*"] == pytest.approx(0.3, abs=0.03)
    assert v.numbers["μeff at the knee"] == pytest.approx(0.3, abs=0.02)


def test_c2_blocked_follows_mu(fig08_runs):
    assert claims.check_c2(fig08_runs).holds


def test_c1_fails_without_saturation(fig08_runs):
    # the blocked runs relabelled as free: μeff = μ everywhere, no saturation
    relabelled = [(sweeps.Run(r.experiment, tuple((k, True if k == "run.rotations" else v)
                                                  for k, v in r.overrides)), d)
                  for r, d in fig08_runs if r.value("run.rotations") is False]
    v = claims.check_c1(relabelled)
    assert not v.holds and not v.parts["slope above μ* below 0.2 (saturation)"]


def test_net_saturation_finds_the_knee_put_in(fig08_runs):
    # synthetic: ΣT⃗ = (−0.98, −0.1) Σ|T|, so the net friction is 0.985 min(μ, 0.3)
    v = claims.check_net_saturation(fig08_runs)
    assert v.holds, v.parts
    assert v.numbers["μ*"] == pytest.approx(0.3, abs=0.03)
    assert v.numbers["net friction at the knee"] == pytest.approx(0.985 * 0.3, abs=0.02)
    for ratio, _ in v.numbers["|ΣT⃗|/Σ|T| (free) per μ"].values():
        assert ratio == pytest.approx(math.hypot(0.98, 0.1))


def test_readings_of_c1_and_c4_give_both_sums(fig08_runs):
    # the blocked runs relabelled as free: SPEC's C1 fails, so the readings are written
    relabelled = [(sweeps.Run(r.experiment, tuple((k, True if k == "run.rotations" else v)
                                                  for k, v in r.overrides)), d)
                  for r, d in fig08_runs if r.value("run.rotations") is False]
    c1, net = claims.check_c1(relabelled), claims.check_net_saturation(relabelled)
    text = readings.reading("C1", c1, net)
    assert "Σ|T|/ΣN" in text and "|ΣT⃗|/ΣN" in text and f"{net.numbers['μ*']:.3f}" in text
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
