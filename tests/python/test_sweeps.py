"""Sweep expansion, run ids and the make fragment (figures/sweeps.py)."""
import sweeps
from catalog import FIGURES, EXPERIMENTS


def test_product_expansion_and_ids():
    sweep = {"contact.mu_wall": [0.1, 0.3], "run.rotations": [True, False],
             "particles.seed": [1, 2, 3]}
    runs = sweeps.expand("fig08", sweep)
    assert len(runs) == 2 * 2 * 3
    assert len({r.id for r in runs}) == len(runs)
    run = [r for r in runs if r.overrides == (("contact.mu_wall", 0.3), ("run.rotations", False),
                                              ("particles.seed", 2))][0]
    assert run.name == "fig08/mu_wall=0.3,rotations=false,seed=2"
    assert run.path == "build/runs/fig08/mu_wall=0.3,rotations=false,seed=2.h5"
    assert run.set_options() == ["--set", "contact.mu_wall=0.3", "--set", "run.rotations=false",
                                 "--set", "particles.seed=2"]


def test_id_does_not_depend_on_sweep_order():
    a = sweeps.expand("x", {"vane.rpm": [500], "contact.mu_wall": [0.2]})[0]
    b = sweeps.expand("x", {"contact.mu_wall": [0.2], "vane.rpm": [500]})[0]
    assert a.id == b.id == "mu_wall=0.2,rpm=500"


def test_clashing_short_names_use_full_keys():
    run = sweeps.expand("x", {"vane.z_min": [-0.2], "probe.z_min": [0.01]})[0]
    assert run.id == "probe.z_min=0.01,vane.z_min=-0.2"


def test_no_sweep_is_one_run():
    runs = sweeps.expand("fig02", {})
    assert [r.id for r in runs] == ["run"] and runs[0].set_options() == []


def test_toml_values():
    assert sweeps.toml_value(True) == "true"
    assert sweeps.toml_value(61764.70588235294) == "61764.70588235294"
    assert sweeps.toml_value([0, 0, -9.81]) == "[0,0,-9.81]"
    assert sweeps.toml_value('a"b') == '"a\\"b"'


def test_select():
    runs = sweeps.expand("e", {"contact.mu_wall": [0.1, 0.2, 0.3], "run.rotations": [True, False]})
    chosen = sweeps.select(runs, {"run.rotations": True, "contact.mu_wall": [0.1, 0.3]})
    assert [r.id for r in chosen] == ["mu_wall=0.1,rotations=true", "mu_wall=0.3,rotations=true"]
    # True must not match 1 (bool is an int in Python)
    assert sweeps.select(sweeps.expand("e", {"particles.seed": [1]}), {"particles.seed": True}) == []


def test_every_figure_selects_runs_of_the_experiment_files():
    for figure, use in FIGURES.items():
        assert use.experiment in EXPERIMENTS
        assert sweeps.select(sweeps.runs(use.experiment), use.where), figure


def test_make_fragment_rules():
    text = sweeps.make_fragment("fig08", FIGURES)
    runs = sweeps.runs("fig08")
    assert text.count("$(RUNNER) build/bin/vanedem run experiments/fig08.toml") == len(runs)
    assert "experiments/fig08.toml experiments/paper.toml build/bin/vanedem" in text
    assert "fig05_RUNS :=" in text and "fig09_RUNS :=" in text and "fig08_RUNS :=" in text
    # no rule line may hold a literal '=' before its ':' (make would read an assignment)
    for line in text.splitlines():
        if line.startswith("$(RUN_") and ":" in line:
            assert "=" not in line.split(":")[0]


def test_progress_counts_up_to_date_files(tmp_path):
    (tmp_path / "experiments").mkdir()
    (tmp_path / "experiments" / "e.toml").write_text("")
    (tmp_path / "build" / "runs" / "e").mkdir(parents=True)
    done = tmp_path / "build" / "runs" / "e" / "a.h5"
    done.write_text("")
    assert sweeps.progress_line(["build/runs/e/a.h5", "build/runs/e/b.h5"], tmp_path) == \
        "[1/2 runs done]"
