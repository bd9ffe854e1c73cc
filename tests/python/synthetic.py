"""Synthetic run files in the layout of docs/output-format.md, for testing the figure scripts
without the engine. The numbers follow simple made-up laws (they are not physics): μeff = min(μ,
0.3) with rotations free, = μ blocked, and the vector sum of T points (−0.98, −0.1) × Σ|T| (so
|ΣT|/ΣN = 0.985 μeff); beads move out as x0 e^{λΩt} with a shear in y. WallSlipField is a slab
of beads with known velocity gradients and a slipping wall layer, for the coarse-graining."""
from __future__ import annotations

import math
from dataclasses import dataclass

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
        if net_friction:
            f.attrs["net_friction_mean"] = float(np.hypot(series["probe_sum_Tx"].sum(),
                                                          series["probe_sum_Tz"].sum()) / sum_N.sum())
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
    g["initial_layer"] = np.floor(position[0][:, 1] / (2 * R)).astype(np.int64)   # as the engine
    g["position"] = position
    g["velocity"] = velocity
    g["spin"] = spin
    g["on_vane"] = on_vane
    g["left_vane"] = left


# ------------------------------------------------ a slab of beads with a slipping wall layer

@dataclass(frozen=True)
class WallSlipField:
    """Beads across the slab of figs 3 and 4 (SPEC §4) with a velocity field of known
    gradients and a slip between the wall layer and the next:

        Vx = vx0 + dvx_dx (x − x0) + dvx_dy (y − y_wall) + slip [bead above the wall layer]
        Vy = dvy_dy (y − y_wall),  Vz = 0

    The wall layer lies at y_wall, just under R (its beads press on the vane); the layers above
    it at upper_y, equally spaced from 2.62 R (a bead resting on the wall layer). Every layer
    holds the same (x, z) lattice, centred on x0, so that over any set of whole layers y is
    uncorrelated with x and z and a least-squares plane's ∂Vx/∂y is Cov(y, Vx)/Var(y). The
    lattice is a sampling of the field, not a packing (its points are closer than 2 R). No
    level lies on the edge of a window y_c ± w R for y_c and w multiples of R/4. Beads outside
    the slab (|x − x0| > 5 R) move with unrelated velocities."""
    radius: float = 0.003               # m
    x0_in_R: float = 33.0
    wall_y_in_R: float = 0.98
    upper_first_in_R: float = 2.62
    upper_step_in_R: float = 0.6
    upper_count: int = 16               # 2.62 R … 11.62 R
    vx0: float = 1.0                    # m/s
    dvx_dx: float = 45.0                # 1/s
    dvx_dy: float = 6.0                 # 1/s
    slip: float = 0.08                  # m/s
    dvy_dy: float = -20.0               # 1/s

    @property
    def upper_y_in_R(self) -> np.ndarray:
        return self.upper_first_in_R + self.upper_step_in_R * np.arange(self.upper_count)

    @property
    def levels_in_R(self) -> np.ndarray:
        return np.concatenate([[self.wall_y_in_R], self.upper_y_in_R])

    def positions(self) -> np.ndarray:
        """[N, 3] vane-frame positions (m): the lattice in the slab, then beads outside it."""
        R = self.radius
        xs = (self.x0_in_R + np.arange(-4.5, 4.6, 1.0)) * R
        zs = np.arange(0.0, 26.0, 2.5) * R
        x, y, z = np.meshgrid(xs, self.levels_in_R * R, zs, indexing="ij")
        inside = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
        outside = inside[::3] + np.array([12 * R, 0.0, 0.0])
        outside[::2, 0] -= 24 * R
        return np.vstack([inside, outside])

    def in_slab(self, positions) -> np.ndarray:
        return np.abs(positions[:, 0] - self.x0_in_R * self.radius) <= 5 * self.radius

    def velocities(self, positions, sign: float = 1.0) -> np.ndarray:
        """[N, 3] vane-frame velocities (m/s) of the field; `sign` = −1 reverses the y-dependent
        part of Vx (shear and slip), as the impact of the vane does for a moment. Beads outside
        the slab get a large shear of the other sign."""
        R = self.radius
        x, y = positions[:, 0], positions[:, 1]
        above = y > self.wall_y_in_R * R + 1e-9
        vx = (self.vx0 + self.dvx_dx * (x - self.x0_in_R * R)
              + sign * (self.dvx_dy * (y - self.wall_y_in_R * R) + self.slip * above))
        vy = self.dvy_dy * (y - self.wall_y_in_R * R)
        vx = np.where(self.in_slab(positions), vx, -500.0 * y)
        return np.column_stack([vx, vy, np.zeros(len(positions))])


def write_wall_slip_run(path, field: WallSlipField, thetas, omega: float, reversed_at=()):
    """A run file holding snapshots of `field` at the angular displacements `thetas` (rad):
    at Ωt = 0 the beads at rest in the lab frame (vane-frame velocity (Ωy, −Ωx, 0)), at the
    others the field, its y-dependent part reversed at the indices in `reversed_at`."""
    position = field.positions()
    velocity = []
    for k, theta in enumerate(thetas):
        if theta == 0:
            velocity.append(np.column_stack([omega * position[:, 1], -omega * position[:, 0],
                                             np.zeros(len(position))]))
        else:
            velocity.append(field.velocities(position, -1.0 if k in reversed_at else 1.0))
    K, N = len(thetas), len(position)
    with h5py.File(path, "w") as f:
        f.attrs["particles.radius"] = field.radius
        f.attrs["omega"] = omega
        f.create_group("series")
        g = f.create_group("snapshots")
        g["time"] = np.asarray(thetas, dtype=float) / omega
        g["position"] = np.broadcast_to(position, (K, N, 3))
        g["velocity"] = np.array(velocity)
        g["left_vane"] = np.zeros((K, N), dtype=np.int8)
