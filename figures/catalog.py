"""Which runs each figure draws: an experiment and a selection of its sweep.

Runs that several figures need are one experiment: figs 5, 8 and 9 share the μ sweep of
experiments/fig08.toml; figs 11 and 12 the μ × Ω × rotations sweep of fig12.toml; figs 3 and 4 the
snapshot runs of fig03.toml; figs 6 and 7 those of fig06.toml; fig 1 is the t = 0 snapshot of the
fig. 2 run. The convergence study (not a figure of the paper) has its own dt sweep.
"""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Use:
    experiment: str
    where: dict = field(default_factory=dict)  # key -> value or list of values (sweeps.select)


FIGURES = {
    "fig01": Use("fig02"),
    "fig02": Use("fig02"),
    "fig03": Use("fig03", {"vane.rpm": 500}),
    "fig04": Use("fig03"),
    "fig05": Use("fig08", {"run.rotations": True, "particles.seed": 1,
                           "contact.mu_wall": [0.1, 0.2, 0.3, 0.4, 0.5]}),
    "fig06": Use("fig06"),
    "fig07": Use("fig06"),
    "fig08": Use("fig08"),
    "fig09": Use("fig08", {"run.rotations": True}),
    "fig10": Use("fig10"),
    "fig11": Use("fig12", {"vane.rpm": 500, "run.rotations": True}),
    "fig12": Use("fig12"),
    "convergence": Use("convergence"),  # the time step's error (figures/time_step.py)
}

EXPERIMENTS = sorted({use.experiment for use in FIGURES.values()})
