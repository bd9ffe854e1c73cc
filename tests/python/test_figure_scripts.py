"""Every figure script and the report run end to end on synthetic run files (no engine)."""
import os
import subprocess
import sys

import pytest

from conftest import REPO

FIGURES = [f"fig{n:02d}" for n in range(1, 13)]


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
