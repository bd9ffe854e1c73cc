"""figures/fig02_anim.py on synthetic run files (no engine): one GIF frame per snapshot."""
import os
import subprocess
import sys

import h5py
import pytest

from conftest import REPO

PIL = pytest.importorskip("PIL.Image")


def frames(path):
    with PIL.open(path) as im:
        return im.n_frames, im.size


def test_fig02_animation_has_a_frame_per_snapshot(synthetic_runs, tmp_path):
    env = dict(os.environ, VANEDEM_RUNS=str(synthetic_runs), VANEDEM_FIGURES_OUT=str(tmp_path))
    r = subprocess.run([sys.executable, str(REPO / "figures" / "fig02_anim.py")], env=env,
                       capture_output=True, text=True, cwd=REPO)
    assert r.returncode == 0, r.stderr
    with h5py.File(synthetic_runs / "fig02" / "run.h5", "r") as f:
        k = f["snapshots/time"].shape[0]
    n, size = frames(tmp_path / "fig02.gif")
    assert n == k > 1
    assert size[0] > 500 and size[1] > 200
    assert not list(tmp_path.glob("*.part*"))


def test_any_run_to_a_named_file(synthetic_runs, tmp_path):
    out = tmp_path / "anim.gif"
    r = subprocess.run([sys.executable, str(REPO / "figures" / "fig02_anim.py"),
                        str(synthetic_runs / "fig02" / "run.h5"), "-o", str(out), "--fps", "4"],
                       capture_output=True, text=True, cwd=REPO)
    assert r.returncode == 0, r.stderr
    assert frames(out)[0] > 1


def test_a_run_without_snapshots_is_refused(tmp_path):
    path = tmp_path / "run.h5"
    with h5py.File(path, "w") as f:
        f.attrs["particles.radius"] = 0.003
        f.create_group("series")["time"] = [0.0]
    r = subprocess.run([sys.executable, str(REPO / "figures" / "fig02_anim.py"), str(path)],
                       capture_output=True, text=True, cwd=REPO)
    assert r.returncode != 0 and "snapshot" in r.stderr
