"""Shared fixtures: the figures/ modules on sys.path, and synthetic run files."""
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "figures"))
sys.path.insert(0, str(Path(__file__).resolve().parent))


def experiment_overrides(experiment: str, run) -> dict:
    """The parameters an experiment file sets, plus the run's sweep values (only the keys the
    synthetic generator reads)."""
    import sweeps
    table = sweeps.load_experiment(experiment)
    values = {f"{section}.{key}": value for section, content in table.items()
              if isinstance(content, dict) and section != "sweep"
              for key, value in content.items()}
    values.update(dict(run.overrides))
    return values


def write_synthetic_runs(root: Path) -> None:
    import catalog
    import sweeps
    import synthetic
    for experiment in catalog.EXPERIMENTS:
        for run in sweeps.runs(experiment):
            path = root / experiment / f"{run.id}.h5"
            path.parent.mkdir(parents=True, exist_ok=True)
            synthetic.write_run(path, experiment_overrides(experiment, run))


@pytest.fixture(scope="session")
def synthetic_runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("runs")
    write_synthetic_runs(root)
    return root
