"""The stored reference run: a fresh run of tests/data/reference.toml against tests/data/reference.h5.

A regression reference, not a check of correctness: the stored file is the engine's own output
(the one test whose expected values are), made by `make reference-run` with the engine of the
commit that stored it. The physics' correctness is checked by the other tests against formulas;
this one says whether a change of the code changed the physics.

The tolerance: every dataset (every series, the radial bins, the exit records and both
snapshots) and every numeric root attribute within TOLERANCE of its own scale (its largest
magnitude). A change of summation order, e.g. `--threads 2`, which sums the forces in another
order, moves the 3000-step run by 2e-11 of the scale at most (measured); a change of the physics
moves it by far more (a change of the midpoint slip or of Kt by 1e-6: docs/architecture.md,
"The reference run"). A test failing here after a change meant to keep the physics: compare with
tools/compare_runs.py; after one meant to change it: `make reference-run`, and say why in the
commit.
"""
import subprocess
import sys
from pathlib import Path

import h5py
import pytest

REPO = Path(__file__).resolve().parents[2]
ENGINE = REPO / "build" / "bin" / "vanedem"
EXPERIMENT = REPO / "tests" / "data" / "reference.toml"
REFERENCE = REPO / "tests" / "data" / "reference.h5"
sys.path.insert(0, str(REPO / "tools"))
import compare_runs  # noqa: E402

TOLERANCE = 1e-8   # of each dataset's scale: 500 times the summation-order change measured


@pytest.fixture(scope="module")
def fresh(tmp_path_factory):
    if not ENGINE.exists():
        pytest.skip(f"{ENGINE} is not built (make engine)")
    out = tmp_path_factory.mktemp("reference") / "run.h5"
    subprocess.run([str(ENGINE), "run", str(EXPERIMENT), "-o", str(out), "--quiet"], check=True)
    return out


def test_reference_holds_every_series_and_a_snapshot():
    with h5py.File(REFERENCE, "r") as f:
        assert f.attrs["bead_count"] == 300
        assert 2000 <= f.attrs["steps"] <= 5000
        assert len(f["series"]) >= 30
        assert f["snapshots/time"].shape[0] == 2 and f["snapshots/time"][1] > 0
        assert "exit" in f


def test_fresh_run_matches_the_reference(fresh):
    result = compare_runs.compare(REFERENCE, fresh)
    off = {name: rel for name, (same, rel) in result.items() if not same and rel > TOLERANCE}
    assert not off, f"datasets off the reference by more than {TOLERANCE:g} of their scale: {off}"
