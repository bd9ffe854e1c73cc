"""Synthetic run files in the layout of docs/output-format.md, for testing the figure scripts
without the engine. The numbers follow simple made-up laws (they are not physics): μeff = min(μ,
0.3) with rotations free, = μ blocked, and the vector sum of T points (−0.98, −0.1) × Σ|T| (so
|ΣT|/ΣN = 0.985 μeff); beads move out as x0 e^{λΩt} with a shear in y."""
from __future__ import annotations

import math

import h5py
import numpy as np

DEFAULTS = {
    "particles.count": 1500, "particles.radius": 0.003, "particles.density": 1768.0,
    "particles.seed": 1, "particles.box_min": [0.0, 0.0, 0.0],
    "particles.box_max": [0.099, 0.069, 0.078], "particles.file": "",
    "contact.kn": 75000.0, "contact.kt": 0.0, "contact.poisson": 0.3,
    "contact.restitution": 0.2, "contact.mu_wall": 0.2, "contact.mu_bead": 0.2,
    "contact.clamp_normal": False, "vane.rpm": 500.0, "vane.length": 0.99,
    "vane.z_min": -0.24, "vane.z_max": 0.15, "gravity.g": [0.0, 0.0, -9.81],
    "run.duration": 0.0, "run.max_duration": 1.0, "run.dt": 0.0, "run.dt_fraction": 0.02,
    "run.rotations": True, "probe.x_center": 0.15, "probe.half_width": 0.03,
    "probe.z_min": 0.009, "probe.z_max": 0.069, "output.series_interval": 1e-4,
    "output.snapshot_interval": 0.002, "output.radial_bins": 5,
}


NET_DIRECTION = (-0.98, -0.1)   # vane-frame (x, z) of ΣT⃗ / Σ|T| in the synthetic runs


def write_run(path, overrides: dict, beads: int = 200, end_time: float = 0.12, seed: int = 0,
              net_friction: bool = True):
    """Write a synthetic run file at `path` with parameters DEFAULTS updated by `overrides`;
    without net_friction, as an engine older than probe_sum_Tx/Tz wrote it."""
    p = dict(DEFAULTS)
    p.update(overrides)
    rng = np.random.default_rng(seed + int(p["particles.seed"]))
    R = p["particles.radius"]
    omega = p["vane.rpm"] * 2 * math.pi / 60
    mu = p["contact.mu_wall"]
    free = bool(p["run.rotations"])
    mass = 4 / 3 * math.pi * R**3 * p["particles.density"]
    if p["run.duration"] > 0:
        end_time = p["run.duration"]
    lam = math.sqrt(1 + mu**2) - mu

    dt_series = p["output.series_interval"]
    time = np.arange(0, end_time + 1e-12, dt_series)
    S, B = len(time), int(p["output.radial_bins"])
    # a made-up time-step error, second order and none at the default dt = tc/50: + 1 % at tc/20
    level = (min(mu, 0.3) if free else mu) * (1 + 25 * (p["run.dt_fraction"] ** 2 - 0.02 ** 2))
    noise = 0.02 if mu <= 0.2 else 0.15
    passage = np.exp(-((time - 0.03) / 0.012) ** 2)          # the flow passes the probe
    sum_N = 0.5 * passage
    sum_T = sum_N * level * (1 + noise * rng.standard_normal(S)).clip(0.2)
    sum_N[0] = sum_T[0] = 0.0
    rs = max(0.0, 1 - mu / 0.3) if free else 1.0
    x_mean = 16 * R * np.exp(lam * omega * time)
    w_vane = 0.5 * mass * beads * (omega * x_mean) ** 2
    e_fric = (0.1 + 0.4 * min(mu, 0.3 if free else mu)) * w_vane
    e_rot = (0.05 * (1 - rs) if free else 0.0) * w_vane
    pp_contacts = np.full((S, B), 50.0)
    pp_sliding = pp_contacts * (0.6 * rs + 0.05 * np.arange(B) / B)
    series = {
        "time": time, "theta": omega * time,
        "probe_sum_T": sum_T, "probe_sum_N": sum_N,
        "probe_sum_Tx": NET_DIRECTION[0] * sum_T, "probe_sum_Tz": NET_DIRECTION[1] * sum_T,
        "probe_contacts": 10 * passage,
        "probe_sliding_ratio": np.full(S, rs),
        "E_trans": 0.4 * w_vane, "E_rot": e_rot, "E_elastic": 1e-4 * w_vane,
        "E_friction": e_fric, "E_damping": 0.05 * w_vane, "W_vane": w_vane,
        "W_disc": np.zeros(S), "x_mean": x_mean,
        "beads_on_vane": np.full(S, beads), "beads_left": np.zeros(S, dtype=np.int64),
        "pp_contacts": pp_contacts, "pp_sliding": pp_sliding,
    }
    # gravity's work closes the energy ledger up to a made-up residual of second order in dt
    taken = (series["E_trans"] - series["E_trans"][0] + series["E_rot"] - series["E_rot"][0]
             + series["E_elastic"] + series["E_friction"] + series["E_damping"])
    series["W_gravity"] = taken - w_vane + 7e-3 * p["run.dt_fraction"] ** 2 * w_vane
    if not net_friction:
        del series["probe_sum_Tx"], series["probe_sum_Tz"]

    with h5py.File(path, "w") as f:
        for key, value in p.items():
            f.attrs[key] = value
        f.attrs["contact.kt_resolved"] = p["contact.kt"] or 2 * 0.7 / 1.7 * p["contact.kn"]
        f.attrs["run.dt_resolved"] = 2.58e-6
        f.attrs["run.contact_time"] = 1.29e-4
        f.attrs["particles.mass"] = mass
        f.attrs["omega"] = omega
        f.attrs["bead_count"] = beads
        f.attrs["end_time"] = end_time
        f.attrs["end_reason"] = "duration"
        f.attrs["mu_eff_mean"] = float(sum_T.sum() / sum_N.sum())
        f.attrs["sliding_ratio_mean"] = rs
        f.attrs["engine_version"] = "synthetic"
        f.attrs["source_revision"] = "none"
        f.attrs["steps"] = int(end_time / 2.58e-6)
        f.attrs["wall_time"] = 1.0
        g = f.create_group("series")
        for key, value in series.items():
            g[key] = value
        if p["output.snapshot_interval"] > 0:
            _write_snapshots(f, p, rng, beads, end_time, omega, lam, rs, free)


def _write_snapshots(f, p, rng, beads, end_time, omega, lam, rs, free):
    R = p["particles.radius"]
    times = np.arange(0, end_time + 1e-12, p["output.snapshot_interval"])
    lo, hi = np.array(p["particles.box_min"]), np.array(p["particles.box_max"])
    r0 = lo + R + rng.random((beads, 3)) * (hi - lo - 2 * R)
    K = len(times)
    position = np.empty((K, beads, 3))
    velocity = np.empty((K, beads, 3))
    spin = np.zeros((K, beads, 3))
    shear = 3.0  # 1/s: radial velocity grows with y
    for k, t in enumerate(times):
        grow = np.exp(lam * omega * t)
        squeeze = np.exp(-0.2 * omega * t)
        y = R + (r0[:, 1] - R) * squeeze
        x = r0[:, 0] * grow + shear * y * t
        position[k] = np.column_stack([x, y, r0[:, 2]])
        velocity[k] = np.column_stack([lam * omega * r0[:, 0] * grow + shear * y,
                                       -0.2 * omega * (y - R), np.zeros(beads)])
        roll = np.where(y < 2 * R, (1 - rs), -0.5 * (1 - rs))   # first layer vs the next
        spin[k, :, 2] = omega - roll * velocity[k, :, 0] / R if free else 0.0
    on_vane = (position[:, :, 1] < 1.01 * R).astype(np.int8)
    left = (position[:, :, 0] > p["vane.length"]).astype(np.int8)
    g = f.create_group("snapshots")
    g["time"] = times
    g["id"] = np.arange(beads, dtype=np.int64)
    g["initial_position"] = position[0]
    g["position"] = position
    g["velocity"] = velocity
    g["spin"] = spin
    g["on_vane"] = on_vane
    g["left_vane"] = left
