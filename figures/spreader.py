"""The spreader beyond the paper: the beads' exit from the vane tips (/exit of
docs/output-format.md) and their ballistic flight to the ground.

Units SI. Lab frame: z vertical, the vanes turn about +z.
"""
from __future__ import annotations

import h5py
import numpy as np

AIR_DENSITY = 1.2          # kg/m^3
SPHERE_DRAG = 0.47         # drag coefficient of a sphere at high Reynolds number


def exits(path):
    """Exit positions (lab, m) and velocities (lab vectors, m/s) of the beads that left through
    the tips, with the bead radius and mass (kg) of the run."""
    with h5py.File(path, "r") as f:
        e = f["exit"]
        tip = e["through_tip"][()] == 1
        position = e["position"][()][tip]
        v_rtz = e["velocity"][()][tip]
        radius = float(f.attrs["particles.radius"])
        mass = float(f.attrs["particles.mass"])
    velocity = lab_velocity(position, v_rtz)
    return position, velocity, radius, mass


def lab_velocity(position, v_rtz):
    """(radial, tangential, vertical) components at each position -> lab (x, y, z) vectors."""
    r = np.hypot(position[:, 0], position[:, 1])
    radial = np.stack([position[:, 0] / r, position[:, 1] / r, np.zeros_like(r)], axis=1)
    tangential = np.stack([-radial[:, 1], radial[:, 0], np.zeros_like(r)], axis=1)
    return (v_rtz[:, :1] * radial + v_rtz[:, 1:2] * tangential
            + v_rtz[:, 2:3] * np.array([0.0, 0.0, 1.0]))


def landing(position, velocity, ground_z, g=9.81, drag_per_mass=0.0, dt=1e-4):
    """Where beads leaving `position` at `velocity` (arrays [n, 3]) hit the plane z = ground_z.

    Without drag (drag_per_mass = 0) the flight is the parabola: the time of flight t solves
    z0 + vz t - g t^2 / 2 = ground_z. With quadratic drag the acceleration is
    -g z - drag_per_mass |v| v, drag_per_mass = rho_air C_d (pi R^2) / (2 m) in 1/m, integrated by
    RK4 with step dt (s) and the crossing interpolated linearly. Returns [n, 2] (x, y) and the
    times of flight [n]."""
    position = np.asarray(position, float)
    velocity = np.asarray(velocity, float)
    if drag_per_mass == 0.0:
        h = position[:, 2] - ground_z
        vz = velocity[:, 2]
        t = (vz + np.sqrt(vz * vz + 2 * g * h)) / g
        return position[:, :2] + velocity[:, :2] * t[:, None], t
    gravity = np.array([0.0, 0.0, -g])

    def accel(v):
        return gravity - drag_per_mass * np.linalg.norm(v, axis=1)[:, None] * v

    x, v = position.copy(), velocity.copy()
    t = np.zeros(len(x))
    landed = np.full((len(x), 2), np.nan)
    t_land = np.full(len(x), np.nan)
    active = np.ones(len(x), bool)
    while active.any():
        xa, va = x[active], v[active]
        k1x, k1v = va, accel(va)
        k2x, k2v = va + 0.5 * dt * k1v, accel(va + 0.5 * dt * k1v)
        k3x, k3v = va + 0.5 * dt * k2v, accel(va + 0.5 * dt * k2v)
        k4x, k4v = va + dt * k3v, accel(va + dt * k3v)
        xn = xa + dt / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
        vn = va + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        idx = np.flatnonzero(active)
        down = xn[:, 2] <= ground_z
        if down.any():
            f = (xa[down, 2] - ground_z) / (xa[down, 2] - xn[down, 2])
            landed[idx[down]] = xa[down, :2] + f[:, None] * (xn[down, :2] - xa[down, :2])
            t_land[idx[down]] = t[idx[down]] + f * dt
            active[idx[down]] = False
        x[idx], v[idx] = xn, vn
        t[idx] += dt
    return landed, t_land


def drag_per_mass(radius, mass, drag_coefficient=SPHERE_DRAG, air_density=AIR_DENSITY):
    """rho C_d A / (2 m), 1/m, for a sphere of the given radius (m) and mass (kg)."""
    return air_density * drag_coefficient * np.pi * radius ** 2 / (2 * mass)
