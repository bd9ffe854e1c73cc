"""Every figure script and the report run end to end on synthetic run files (no engine)."""
import os
import subprocess
import sys

import pytest

from conftest import REPO

import catalog

FIGURES = list(catalog.FIGURES)


@pytest.fixture(scope="module")
def figure_env(synthetic_runs, tmp_path_factory):
    out = tmp_path_factory.mktemp("out")
    env = dict(os.environ, VANEDEM_RUNS=str(synthetic_runs), VANEDEM_FIGURES_OUT=str(out))
    return env, out


@pytest.mark.parametrize("figure", FIGURES)
def test_figure_script_writes_png_and_pdf(figure, figure_env):
    env, out = figure_env
    result = subprocess.run([sys.executable, str(REPO / "figures" / f"{figure}.py")], env=env,
                            capture_output=True, text=True, cwd=REPO)
    assert result.returncode == 0, result.stderr
    assert (out / f"{figure}.png").stat().st_size > 10_000
    assert (out / f"{figure}.pdf").stat().st_size > 1_000


def test_report_names_every_figure_and_claim(figure_env):
    env, out = figure_env
    result = subprocess.run([sys.executable, str(REPO / "figures" / "report.py")], env=env,
                            capture_output=True, text=True, cwd=REPO)
    assert result.returncode == 0, result.stderr
    text = (out / "REPORT.md").read_text()
    for figure in FIGURES:
        assert f"![{figure}]({figure}.png)" in text
    for n in range(1, 11):
        assert f"| C{n} |" in text


@pytest.mark.parametrize("figure", ["fig08", "fig09"])
def test_net_friction_curve_is_skipped_for_old_run_files(figure, tmp_path):
    """Run files from an engine older than probe_sum_Tx/Tz: figs 8 and 9 are drawn without the
    net friction and say why; the report says it is not available."""
    import catalog
    import sweeps
    import synthetic
    from conftest import experiment_overrides
    runs, out = tmp_path / "runs", tmp_path / "out"
    use = catalog.FIGURES[figure]
    for run in sweeps.select(sweeps.runs(use.experiment), use.where):
        path = runs / use.experiment / f"{run.id}.h5"
        path.parent.mkdir(parents=True, exist_ok=True)
        synthetic.write_run(path, experiment_overrides(use.experiment, run), net_friction=False)
    env = dict(os.environ, VANEDEM_RUNS=str(runs), VANEDEM_FIGURES_OUT=str(out))
    result = subprocess.run([sys.executable, str(REPO / "figures" / f"{figure}.py")], env=env,
                            capture_output=True, text=True, cwd=REPO)
    assert result.returncode == 0, result.stderr
    assert "no net-friction" in result.stderr and "older engine" in result.stderr
    assert (out / f"{figure}.png").exists()
