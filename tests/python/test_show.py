"""`vanedem show OUT.h5` prints the values that are in the file: each printed value against h5py's
reading of the same file, the energy ledger's residual recomputed here from /series, and one-line
errors for files that are not run outputs."""
import math
import os
import subprocess
from pathlib import Path

import h5py
import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
ENGINE = Path(os.environ.get("VANEDEM", REPO / "build" / "bin" / "vanedem"))
PAPER = REPO / "experiments" / "paper.toml"
SETS = ["particles.count=120", "run.duration=0.02", "contact.mu_wall=0.3", "run.rotations=false",
        "output.snapshot_interval=0.01"]


@pytest.fixture(scope="module")
def shown(tmp_path_factory):
    if not ENGINE.exists():
        pytest.skip(f"{ENGINE} is not built (make engine)")
    out = tmp_path_factory.mktemp("show") / "run.h5"
    args = [str(ENGINE), "run", str(PAPER), "--quiet", "-o", str(out)]
    for s in SETS:
        args += ["--set", s]
    subprocess.run(args, check=True)
    r = subprocess.run([str(ENGINE), "show", str(out)], capture_output=True, text=True, check=True)
    assert r.stderr == ""
    # Sections: a line without indentation; entries: "  name  value [unit] [note]".
    sections, section = {}, None
    for line in r.stdout.splitlines():
        if not line.strip():
            continue
        if not line.startswith("  "):
            section = line.split()[0]
            sections.setdefault(section, [])
        else:
            name, _, rest = line.strip().partition(" ")
            sections[section].append((name, rest.strip()))
    return out, sections, r.stdout


def entries(sections, section):
    return dict(sections[section])


def value(text):
    """The value of an entry: its first word, or a bracketed vector, or a quoted string."""
    if text.startswith("["):
        return [float(v) for v in text[1:text.index("]")].split(",")]
    if text.startswith('"'):
        return text[1:text.index('"', 1)]
    return text.split()[0]


def close(printed, actual):
    """Printed with 6 significant digits."""
    if isinstance(actual, float) and math.isnan(actual):
        return printed == "nan"
    return float(printed) == pytest.approx(float(actual), rel=6e-6, abs=1e-300)


def test_provenance(shown):
    out, sections, _ = shown
    p = sections["provenance"]
    d = dict(p)
    with h5py.File(out, "r") as f:
        a = f.attrs
        assert d["engine_version"] == a["engine_version"]
        assert d["source_revision"] == a["source_revision"]
        assert d["experiment_file"] == a["experiment_file"]
        assert [v for k, v in p if k == "override"] == a["overrides"].splitlines() == SETS


def test_parameters_as_in_the_file(shown):
    out, sections, _ = shown
    params = entries(sections, "parameters")
    with h5py.File(out, "r") as f:
        keys = [k for k in f.attrs if "." in k and k not in
                {"contact.kt_resolved", "contact.bn_pair", "contact.bn_wall", "run.dt_resolved",
                 "run.contact_time", "particles.mass"}]
        assert sorted(params) == sorted(keys)
        for key in keys:
            actual, printed = f.attrs[key], params[key]
            if isinstance(actual, str):
                assert value(printed) == actual, key
            elif np.ndim(actual) == 1:
                np.testing.assert_allclose(value(printed), actual, rtol=6e-6, err_msg=key)
            elif printed.split()[0] in ("true", "false"):
                assert printed.split()[0] == ("true" if actual else "false"), key
            else:
                assert close(value(printed), actual), key
    # What the run changed is marked, with the default.
    assert params["contact.mu_wall"].startswith("0.3") and "* (default 0.2)" in params["contact.mu_wall"]
    assert params["run.rotations"].startswith("false") and "* (default true)" in params["run.rotations"]
    assert "*" not in params["contact.kn"]
    assert params["contact.kn"] == "75000 N/m"


def test_resolved_and_summary(shown):
    out, sections, _ = shown
    resolved, summary = entries(sections, "resolved"), entries(sections, "summary")
    with h5py.File(out, "r") as f:
        a = f.attrs
        for key in ["contact.kt_resolved", "contact.bn_pair", "contact.bn_wall", "run.contact_time",
                    "run.dt_resolved", "particles.mass", "omega", "bead_count"]:
            assert close(value(resolved[key]), a[key]), key
        assert summary["end_reason"] == a["end_reason"] == "duration"
        assert int(summary["steps"]) == a["steps"]
        for key in ["end_time", "wall_time", "mu_eff_mean", "sliding_ratio_mean"]:
            assert close(value(summary[key]), a[key]), key
        assert close(value(summary["bead_steps_per_second"]), a["steps"] * a["bead_count"] / a["wall_time"])
        assert int(summary["snapshots"]) == f["snapshots/time"].shape[0]


def test_energies_at_the_end_and_the_ledger(shown):
    out, sections, stdout = shown
    energies = entries(sections, "energies")
    with h5py.File(out, "r") as f:
        s = {k: f["series"][k][:] for k in f["series"] if f["series"][k].ndim == 1}
    assert f"t = {s['time'][-1]:.6g} s" in stdout
    names = ["E_trans", "E_rot", "E_elastic", "E_friction", "E_damping", "W_vane", "W_gravity"]
    names += ["W_disc"] if "W_disc" in s else []
    for name in names:
        assert energies[name].endswith(" J")
        assert close(value(energies[name]), s[name][-1]), name
    supplied = s["W_vane"][-1] + s["W_gravity"][-1] + (s["W_disc"][-1] if "W_disc" in s else 0.0)
    taken = (s["E_trans"][-1] - s["E_trans"][0] + s["E_rot"][-1] - s["E_rot"][0] + s["E_elastic"][-1]
             + s["E_friction"][-1] + s["E_damping"][-1])
    residual = supplied - taken
    assert float(value(energies["ledger_residual"])) == pytest.approx(residual, rel=1e-4, abs=1e-15)
    assert close(value(energies["ledger_residual/W_vane"]), residual / s["W_vane"][-1])


def test_toml(shown):
    out, _, _ = shown
    r = subprocess.run([str(ENGINE), "show", "--toml", str(out)], capture_output=True, text=True, check=True)
    with h5py.File(out, "r") as f:
        assert f.attrs["experiment_toml"] in r.stdout


@pytest.mark.parametrize("make", ["missing", "not_hdf5", "no_attributes"])
def test_bad_files_give_one_line(tmp_path, make):
    if not ENGINE.exists():
        pytest.skip(f"{ENGINE} is not built (make engine)")
    path = tmp_path / "x.h5"
    if make == "not_hdf5":
        path.write_text("not a run\n")
    elif make == "no_attributes":
        with h5py.File(path, "w") as f:
            f["something"] = [1.0]
    r = subprocess.run([str(ENGINE), "show", str(path)], capture_output=True, text=True)
    if make == "no_attributes":
        # An HDF5 file that is not a run: what is missing is said, not invented.
        assert r.returncode == 0
        assert "(missing)" in r.stdout
        return
    assert r.returncode == 2
    assert len(r.stderr.strip().splitlines()) == 1 and str(path) in r.stderr
