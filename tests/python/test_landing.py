"""Ballistic landing of figures/spreader.py against the formulas, computed here."""
import math

import numpy as np
import pytest

import spreader


def test_parabola_lands_where_the_formula_says():
    # From 0.8 m above the ground at (20, 5, 2) m/s: t solves 0.8 + 2 t - 9.81 t^2 / 2 = 0.
    g, h = 9.81, 0.8
    t = (2 + math.sqrt(4 + 2 * g * h)) / g
    xy, t_flight = spreader.landing(np.array([[0.5, 0.1, 0.0]]), np.array([[20.0, 5.0, 2.0]]), ground_z=-h)
    assert t_flight[0] == pytest.approx(t, rel=1e-12)
    assert xy[0] == pytest.approx([0.5 + 20 * t, 0.1 + 5 * t], rel=1e-12)


def test_negligible_drag_is_the_parabola():
    p, v = np.array([[0.0, 0.0, 0.0]]), np.array([[30.0, -10.0, 1.0]])
    xy0, _ = spreader.landing(p, v, ground_z=-1.0)
    xy1, _ = spreader.landing(p, v, ground_z=-1.0, drag_per_mass=1e-9)
    assert xy1[0] == pytest.approx(xy0[0], rel=1e-5)


def test_drag_reaches_terminal_velocity():
    # Falling from rest with quadratic drag k: v(t) = v_t tanh(g t / v_t), v_t = sqrt(g / k),
    # so the fall height is h = (v_t^2 / g) ln cosh(g t / v_t).
    g, k, h = 9.81, 0.05, 50.0
    vt = math.sqrt(g / k)
    t_expected = vt / g * math.acosh(math.exp(g * h / vt ** 2))
    _, t = spreader.landing(np.array([[0.0, 0.0, h]]), np.array([[0.0, 0.0, 0.0]]), ground_z=0.0,
                            drag_per_mass=k, dt=1e-3)
    assert t[0] == pytest.approx(t_expected, rel=1e-4)


def test_lab_velocity_from_radial_tangential_vertical():
    # At (0, 2, 0) the radial direction is +y and the tangential one (z x radial) is -x.
    v = spreader.lab_velocity(np.array([[0.0, 2.0, 0.0]]), np.array([[3.0, 4.0, 5.0]]))
    assert v[0] == pytest.approx([-4.0, 3.0, 5.0])


def test_drag_per_mass_of_a_bead():
    # The paper's bead: R = 3 mm, m = 0.2 g.
    m = 4 / 3 * math.pi * 0.003 ** 3 * 1768
    assert spreader.drag_per_mass(0.003, m) == pytest.approx(1.2 * 0.47 * math.pi * 0.003 ** 2 / (2 * m))
