"""The claim checks on synthetic runs built to follow the paper's fig. 8: μeff = min(μ, 0.3)
with rotations free, = μ blocked (tests/python/synthetic.py), so C1 and C2 must hold, and the
knee and the plateau must come out where they were put."""
import pytest

import claims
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
