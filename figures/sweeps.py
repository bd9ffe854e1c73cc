"""Experiment files -> runs: [sweep] expansion, run ids, file paths, make fragments.

An experiment is experiments/<name>.toml (docs/experiments.md). Its [sweep] table maps
parameter keys ("contact.mu_wall") to lists; the runs are the product of the lists. A run's id is
built from its overrides with the short key names, sorted, e.g. "mu_wall=0.3,rotations=false,seed=2"
(the full dotted key is used where two swept keys share a short name); an experiment without
[sweep] has the single run "run". The run's HDF5 file is build/runs/<experiment>/<id>.h5.

Command line (only the standard library, so any Python >= 3.11 runs it):
  sweeps.py list EXP            one line per run: id, path, --set options
  sweeps.py make EXP            the make fragment of EXP on stdout (build/mk/EXP.mk)
  sweeps.py progress FILE...    "[k/n runs done]": how many FILEs exist and are newer than inputs
"""
from __future__ import annotations

import itertools
import os
import shlex
import sys
import tomllib
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
EXPERIMENTS_DIR = "experiments"
RUNS_DIR = "build/runs"
ENGINE = "build/bin/vanedem"
SHARED_FILE = "experiments/paper.toml"


@dataclass(frozen=True)
class Run:
    experiment: str
    overrides: tuple  # ((dotted key, value), ...) in the order of the [sweep] table

    @property
    def id(self) -> str:
        return run_id(self.overrides)

    @property
    def name(self) -> str:
        """experiment/id, e.g. fig08/mu_wall=0.3,rotations=false,seed=2"""
        return f"{self.experiment}/{self.id}"

    @property
    def path(self) -> str:
        """Path of the run's HDF5 file, relative to the repository."""
        return f"{RUNS_DIR}/{self.experiment}/{self.id}.h5"

    @property
    def experiment_file(self) -> str:
        return f"{EXPERIMENTS_DIR}/{self.experiment}.toml"

    def value(self, key: str):
        return dict(self.overrides)[key]

    def set_options(self) -> list[str]:
        """The engine's --set options for this run."""
        out = []
        for key, value in self.overrides:
            out += ["--set", f"{key}={toml_value(value)}"]
        return out

    def command(self, engine: str = ENGINE, output: str | None = None) -> list[str]:
        return [engine, "run", self.experiment_file, *self.set_options(),
                "-o", output or self.path, "--quiet"]


def toml_value(value) -> str:
    """A Python value written as a TOML value, as --set parses it."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, list):
        return "[" + ",".join(toml_value(v) for v in value) + "]"
    raise TypeError(f"cannot write {value!r} as a TOML value")


_SAFE = set("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._+-[]")


def _id_text(value) -> str:
    text = toml_value(value).replace('"', "")
    return "".join(c if c in _SAFE else "_" for c in text).replace("[", "(").replace("]", ")")


def run_id(overrides) -> str:
    """Id of a run from its overrides: short key names, sorted, 'key=value' joined by ','."""
    if not overrides:
        return "run"
    short = [k.rsplit(".", 1)[-1] for k, _ in overrides]
    names = [s if short.count(s) == 1 else k for s, (k, _) in zip(short, overrides)]
    pairs = sorted(f"{n}={_id_text(v)}" for n, (_, v) in zip(names, overrides))
    return ",".join(pairs)


def load_experiment(name: str, root: Path = REPO) -> dict:
    path = root / EXPERIMENTS_DIR / f"{name}.toml"
    with open(path, "rb") as f:
        return tomllib.load(f)


def sweep_table(name: str, root: Path = REPO) -> dict:
    sweep = load_experiment(name, root).get("sweep", {})
    for key, values in sweep.items():
        if not isinstance(values, list) or not values:
            raise ValueError(f"experiments/{name}.toml: [sweep] {key} must be a non-empty list")
    return sweep


def expand(name: str, sweep: dict) -> list[Run]:
    """The runs of experiment `name` for a [sweep] table: the product of its lists."""
    keys = list(sweep)
    return [Run(name, tuple(zip(keys, combo)))
            for combo in itertools.product(*(sweep[k] for k in keys))]


def runs(name: str, root: Path = REPO) -> list[Run]:
    return expand(name, sweep_table(name, root))


def select(run_list, where: dict | None) -> list[Run]:
    """Runs whose overrides match `where` (key -> value, or key -> list of allowed values)."""
    if not where:
        return list(run_list)
    out = []
    for run in run_list:
        values = dict(run.overrides)
        ok = True
        for key, want in where.items():
            allowed = want if isinstance(want, list) else [want]
            if key not in values or not any(_same(values[key], a) for a in allowed):
                ok = False
                break
        if ok:
            out.append(run)
    return out


def _same(a, b) -> bool:
    if isinstance(a, bool) or isinstance(b, bool):
        return a is b
    return a == b


# ---------------------------------------------------------------------------- make fragments

def _var(run: Run) -> str:
    """Make variable holding the run's path (file names with '=' can't be written in a rule)."""
    return "RUN_" + "".join(c if c.isalnum() else "_" for c in run.name)


def make_fragment(name: str, figures: dict, root: Path = REPO) -> str:
    """Make rules of experiment `name`: one file target per run, and for every figure that
    draws on it a variable figNN_RUNS listing the runs it needs."""
    run_list = runs(name, root)
    lines = [f"# generated by figures/sweeps.py from {EXPERIMENTS_DIR}/{name}.toml; do not edit", ""]
    for run in run_list:
        lines.append(f"{_var(run)} := {run.path}")
    lines.append(f"{name}_EXPERIMENT_RUNS := " + " ".join(f"$({_var(r)})" for r in run_list))
    lines.append(f"ALL_RUNS += $({name}_EXPERIMENT_RUNS)")
    for fig, use in sorted(figures.items()):
        if use.experiment == name:
            chosen = select(run_list, use.where)
            lines.append(f"{fig}_RUNS := " + " ".join(f"$({_var(r)})" for r in chosen))
    lines.append("")
    deps = f"{EXPERIMENTS_DIR}/{name}.toml {SHARED_FILE} {ENGINE}"
    for run in run_list:
        args = " ".join(shlex.quote(a).replace("$", "$$") for a in run.set_options())
        lines += [
            f"$({_var(run)}): {deps}",
            "\t@mkdir -p $(@D)",
            f"\t@echo 'run {run.name}'",
            f"\t$(RUNNER) {ENGINE} run {' '.join(filter(None, [run.experiment_file, args]))} "
            "-o '$@' --quiet --resume-if-possible",
            "\t@$(PY) figures/sweeps.py progress $(GOAL_RUNS)",
            "",
        ]
    return "\n".join(lines)


def up_to_date(path: str, root: Path = REPO) -> bool:
    """True when the run file exists and is newer than the engine and its experiment files."""
    target = root / path
    if not target.exists():
        return False
    experiment = Path(path).parent.name
    inputs = [root / ENGINE, root / SHARED_FILE, root / EXPERIMENTS_DIR / f"{experiment}.toml"]
    mtime = target.stat().st_mtime
    return all(not p.exists() or p.stat().st_mtime <= mtime for p in inputs)


def progress_line(paths, root: Path = REPO) -> str:
    paths = sorted(set(paths))
    done = sum(up_to_date(p, root) for p in paths)
    return f"[{done}/{len(paths)} runs done]"


def main(argv: list[str]) -> int:
    if len(argv) >= 2 and argv[0] == "list":
        for run in runs(argv[1]):
            print(run.name, run.path, " ".join(run.set_options()))
        return 0
    if len(argv) == 2 and argv[0] == "make":
        sys.path.insert(0, str(Path(__file__).resolve().parent))
        from catalog import FIGURES
        sys.stdout.write(make_fragment(argv[1], FIGURES))
        return 0
    if argv and argv[0] == "progress":
        print(progress_line(argv[1:]))
        return 0
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    os.chdir(REPO)
    sys.exit(main(sys.argv[1:]))
