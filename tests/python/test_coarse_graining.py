"""The coarse-graining of figs 3 and 4 (figures/coarse_graining.py) on synthetic bead fields
whose velocity gradients are known."""
import math

import numpy as np
import pytest

import coarse_graining as cg

R = 0.003
OMEGA = 500 * 2 * math.pi / 60


def linear_flow(beads=3000, seed=0):
    """Beads filling x ∈ [20 R, 46 R], y ∈ [R, 12 R], z ∈ [0, 26 R] with the velocity field
    v = V0 + G r, G known."""
    rng = np.random.default_rng(seed)
    pos = np.column_stack([rng.uniform(20 * R, 46 * R, beads), rng.uniform(R, 12 * R, beads),
                           rng.uniform(0, 26 * R, beads)])
    G = np.array([[40.0, 25.0, 3.0], [-2.0, -60.0, 1.0], [0.5, 0.0, -4.0]])   # 1/s
    V0 = np.array([0.5, -0.2, 0.1])
    return pos, V0 + pos @ G.T, G


def test_linear_fit_returns_the_gradient_of_a_linear_field():
    pos, vel, G = linear_flow()
    a, grad = cg.linear_fit(pos, vel)
    np.testing.assert_allclose(grad, G, rtol=1e-10, atol=1e-9)
    np.testing.assert_allclose(a, vel.mean(axis=0), rtol=1e-12)


def test_slab_fields_of_a_linear_field():
    pos, vel, G = linear_flow()
    x0, layers = 33 * R, np.array(cg.LAYER_Y) * R
    fields = cg.slab_fields(pos, vel, np.ones(len(pos), bool), x0, layers, R)
    np.testing.assert_allclose(fields["dVx_dx"], G[0, 0], rtol=1e-9)
    np.testing.assert_allclose(fields["dVx_dy"], G[0, 1], rtol=1e-9)
    np.testing.assert_allclose(fields["dVy_dy"], G[1, 1], rtol=1e-9)
    in_slab = np.abs(pos[:, 0] - x0) <= 5 * R
    assert fields["h"][0] == pytest.approx(pos[in_slab, 1].max() + R)
    assert fields["Vx"][0] == pytest.approx(vel[in_slab, 0].mean())


def test_one_layer_gives_no_y_gradient():
    pos, vel, _ = linear_flow()
    pos[:, 1] = R       # every bead on the vane
    fields = cg.slab_fields(pos, vel, np.ones(len(pos), bool), 33 * R, [R], R)
    assert np.isnan(fields["dVx_dy"][0])


def test_inertial_numbers_equal_the_formulas():
    # SPEC §4 (paper Eqs. 2, 6): I = ∂yVx R √(π/(3ΩVx(h−y))), J = ∂yVy R √(π/(3xΩ²(h−y))),
    # J' = ∂xVx R √(π/(3ΩVx(h−y))).
    fields = {"h": np.array([12 * R, 12 * R]), "Vx": np.array([2.0, 2.0]),
              "dVx_dy": np.array([30.0, 20.0]), "dVy_dy": np.array([-50.0, -40.0]),
              "dVx_dx": np.array([45.0, 44.0])}
    y = np.array([R, 3 * R])
    x = 33 * R
    got = cg.inertial_numbers(fields, x, y, OMEGA, R)
    for i in range(2):
        depth = 12 * R - y[i]
        assert got["I"][i] == pytest.approx(fields["dVx_dy"][i] * R *
                                            math.sqrt(math.pi / (3 * OMEGA * 2.0 * depth)))
        assert got["J"][i] == pytest.approx(fields["dVy_dy"][i] * R *
                                            math.sqrt(math.pi / (3 * x * OMEGA**2 * depth)))
        assert got["Jp"][i] == pytest.approx(fields["dVx_dx"][i] * R *
                                             math.sqrt(math.pi / (3 * OMEGA * 2.0 * depth)))


def test_inertial_numbers_undefined_above_the_flow_or_backward():
    fields = {"h": np.array([2 * R, 12 * R]), "Vx": np.array([2.0, -1.0]),
              "dVx_dy": np.array([30.0, 30.0]), "dVy_dy": np.array([-5.0, -5.0]),
              "dVx_dx": np.array([45.0, 45.0])}
    got = cg.inertial_numbers(fields, 33 * R, np.array([3 * R, 3 * R]), OMEGA, R)
    assert np.isnan(got["I"]).all() and np.isnan(got["J"][0]) and np.isfinite(got["J"][1])
