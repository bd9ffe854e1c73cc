"""The engine's HDF5 output against docs/output-format.md: every dataset and attribute the
document lists exists with the documented shape, and the values obey identities that follow from
their definitions (not from earlier output)."""
import math
import subprocess
from pathlib import Path

import h5py
import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
ENGINE = REPO / "build" / "bin" / "vanedem"



def documented_series(shape: str) -> list[str]:
    """The /series datasets docs/output-format.md lists with the given shape ("[S]", "[S, B]"):
    the document is the one list the engine's output is held to."""
    text = (REPO / "docs" / "output-format.md").read_text()
    section = text[text.index("## /series"):]
    section = section[:section.index("\n## ", 1)]
    names = []
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) >= 2 and cells[1] == shape:
            names += [n.strip() for n in cells[0].split(",")]
    return names


SERIES_1D = documented_series("[S]")
SERIES_BINS = documented_series("[S, B]")
ROOT_ATTRS = ["contact.kt_resolved", "contact.bn_pair", "contact.bn_wall", "run.dt_resolved",
              "run.contact_time", "particles.mass", "omega", "bead_count", "steps", "end_time",
              "end_reason", "mu_eff_mean", "mu_eff_all_mean", "net_friction_mean", "sliding_ratio_mean", "wall_time", "experiment_file",
              "experiment_toml", "overrides", "engine_version", "source_revision"]


def test_python_definitions_agree_with_the_engine(run_file):
    """Where figures/vanedem_data.py computes what the engine also gives: the series' interval
    means weighted by their rows' steps (μeff(t) of fig. 5) sum to the engine's run means, and
    its layer index (the layers at later snapshots, figs 6 and 7) is the engine's initial_layer
    (engine/layer.hpp) at t = 0."""
    import vanedem_data as vd
    s = run_file["series"]
    time = s["time"][:]
    steps = np.ones(time.shape)
    steps[1:] = np.rint(np.diff(time) / dt(run_file))
    data = vd.RunData(run_file.filename)
    np.testing.assert_array_equal(vd.row_steps(data), steps)
    assert vd.mu_eff(s["probe_sum_T"][:], s["probe_sum_N"][:], steps) == pytest.approx(
        run_file.attrs["mu_eff_mean"], rel=1e-9)
    assert vd.net_friction(s["probe_sum_Tx"][:], s["probe_sum_Tz"][:], s["probe_sum_N"][:], steps) == \
        pytest.approx(run_file.attrs["net_friction_mean"], rel=1e-9)
    assert vd.run_mu_eff(data) == run_file.attrs["mu_eff_mean"]
    assert vd.run_net_friction(data) == run_file.attrs["net_friction_mean"]
    snap = run_file["snapshots"]
    R = run_file.attrs["particles.radius"]
    np.testing.assert_array_equal(vd.layer_index(snap["initial_position"][:, 1], R),
                                  snap["initial_layer"][:])
    assert snap["initial_layer"][:].max() >= 5   # the packing spans several layers


def dt(f):
    return f.attrs["run.dt_resolved"]


@pytest.fixture(scope="module")
def run_file(tmp_path_factory):
    if not ENGINE.exists():
        pytest.skip(f"{ENGINE} is not built (make engine)")
    out = tmp_path_factory.mktemp("layout") / "run.h5"
    # 300 beads for 30 ms: the impact and the flow along the vane through the probe.
    subprocess.run([str(ENGINE), "run", str(REPO / "experiments" / "paper.toml"),
                    "--set", "particles.count=300", "--set", "run.duration=0.03",
                    "--set", "output.snapshot_interval=0.002", "--set", "output.radial_bins=4",
                    "-o", str(out), "--quiet"], check=True)
    with h5py.File(out, "r") as f:
        yield f


def test_series_datasets_and_shapes(run_file):
    s = run_file["series"]
    rows = s["time"].shape[0]
    # A row every round(interval / dt) steps from t = 0, and one at the last step.
    steps, every = round(0.03 / dt(run_file)), round(1e-4 / dt(run_file))
    assert rows == steps // every + 1 + (1 if steps % every else 0)
    for name in SERIES_1D:
        assert s[name].shape == (rows,), name
        assert s[name].dtype == np.float64, name
    assert SERIES_BINS == ["pp_contacts", "pp_sliding"]
    for name in SERIES_BINS:
        assert s[name].shape == (rows, 4), name
    # nothing beyond what the document lists
    assert sorted(s) == sorted(SERIES_1D + SERIES_BINS)
    assert np.all(np.diff(s["time"][:]) > 0)
    omega = 500 * 2 * math.pi / 60
    np.testing.assert_allclose(s["theta"][:], omega * s["time"][:], rtol=1e-12)
    assert np.all(s["pp_sliding"][:] <= s["pp_contacts"][:])
    # |sum of vectors| <= sum of magnitudes (the triangle inequality), row by row.
    assert np.all(np.hypot(s["probe_sum_Tx"][:], s["probe_sum_Tz"][:]) <= s["probe_sum_T"][:] * (1 + 1e-12) + 1e-15)


def test_snapshots_datasets_and_shapes(run_file):
    snap = run_file["snapshots"]
    k, n = snap["time"].shape[0], 300
    assert k == round(0.03 / dt(run_file)) // round(0.002 / dt(run_file)) + 1
    assert snap["id"].shape == (n,)
    assert snap["initial_position"].shape == (n, 3)
    assert snap["initial_layer"].shape == (n,) and snap["initial_layer"].dtype == np.int64
    for name in ["position", "velocity", "spin"]:
        assert snap[name].shape == (k, n, 3), name
    for name in ["on_vane", "left_vane"]:
        assert snap[name].shape == (k, n), name
    # At t = 0 the vane frame is the lab frame and the beads are at rest in the lab, so their
    # velocity relative to the vane is -Omega z x r, in vane-frame components.
    omega = run_file.attrs["omega"]
    r = snap["position"][0]
    expected = np.stack([omega * r[:, 1], -omega * r[:, 0], np.zeros(n)], axis=1)
    np.testing.assert_allclose(snap["velocity"][0], expected, atol=1e-12)
    np.testing.assert_array_equal(snap["position"][0], snap["initial_position"][:])
    # The initial box, SPEC §2: x in [0, 33 R], y in [0, 23 R], z in [0, 26 R], whole beads.
    R = 0.003
    assert np.all(r >= R - 1e-12) and np.all(r <= np.array([33, 23, 26]) * R - R + 1e-12)


def test_exit_datasets(run_file):
    e = run_file["exit"]
    n = 300
    for name, shape in [("time", (n,)), ("position", (n, 3)), ("velocity", (n, 3)), ("angle", (n,)),
                        ("through_tip", (n,))]:
        assert e[name].shape == shape, name
    # After 30 ms at 500 rpm no bead has reached the tip at 0.99 m: none has left through it.
    assert not np.any(e["through_tip"][:])


def test_root_attributes(run_file):
    a = run_file.attrs
    for name in ROOT_ATTRS:
        assert name in a, name
    assert a["contact.mu_wall"] == 0.2 and a["vane.rpm"] == 500.0
    assert a["bead_count"] == 300
    # Kt from the Poisson ratio, m from the density: SPEC §3 by hand.
    assert a["contact.kt_resolved"] == pytest.approx(2 * (1 - 0.3) / (2 - 0.3) * 75e3, rel=1e-12)
    assert a["particles.mass"] == pytest.approx(4 / 3 * math.pi * 0.003**3 * 1768, rel=1e-12)
    assert a["run.dt_resolved"] == pytest.approx(a["run.contact_time"] / 50, rel=1e-12)
    assert "particles.count=300" in a["overrides"]
    assert "[contact]" in a["experiment_toml"]
    assert a["end_reason"] == "duration"


def test_mu_eff_mean_is_the_force_weighted_mean(run_file):
    """mu_eff_mean = sum_t sum|T| / sum_t sum N; the series holds interval means, so the same ratio
    follows from the series weighted by the number of steps in each interval."""
    s = run_file["series"]
    steps = np.concatenate([[1], np.round(np.diff(s["time"][:]) / dt(run_file))])
    T, N = (steps * s["probe_sum_T"][:]).sum(), (steps * s["probe_sum_N"][:]).sum()
    assert N > 0
    assert run_file.attrs["mu_eff_mean"] == pytest.approx(T / N, rel=1e-9)
    T_all, N_all = (steps * s["probe_sum_T_all"][:]).sum(), (steps * s["probe_sum_N_all"][:]).sum()
    assert run_file.attrs["mu_eff_all_mean"] == pytest.approx(T_all / N_all, rel=1e-9)


def test_probe_pressing_contacts_are_a_subset(run_file):
    """The pressing contacts (N > 0) are some of the probe's contacts: fewer of them, the same
    tangential forces (T = 0 when N <= 0), and a larger sum of N (the others' N <= 0)."""
    s = run_file["series"]
    assert np.all(s["probe_contacts"][:] <= s["probe_contacts_all"][:])
    np.testing.assert_allclose(s["probe_sum_T"][:], s["probe_sum_T_all"][:], rtol=1e-12, atol=1e-15)
    assert np.all(s["probe_sum_N"][:] >= s["probe_sum_N_all"][:] - 1e-12 * np.abs(s["probe_sum_N"][:]))


def test_energies_by_kind_of_contact_add_up(run_file):
    s = run_file["series"]
    scale = np.abs(s["W_vane"][-1])
    for term in ["E_elastic", "E_friction", "E_damping"]:
        parts = s[term + "_bead"][:] + s[term + "_vane"][:] + s[term + "_disc"][:]
        np.testing.assert_allclose(s[term][:], parts, rtol=0, atol=1e-12 * scale, err_msg=term)
    # No disc in this run.
    for term in ["E_elastic_disc", "E_friction_disc", "E_damping_disc", "W_disc"]:
        assert np.all(s[term][:] == 0.0), term
