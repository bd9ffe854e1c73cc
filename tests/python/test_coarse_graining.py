"""The coarse-graining of figs 3 and 4 (figures/coarse_graining.py) on synthetic bead fields
whose velocity gradients are known: a linear field, and a wall layer that slips on the next
(tests/python/synthetic.py, WallSlipField), where each gradient estimate is checked against
the least-squares value computed here from the field's formula."""
import math

import numpy as np
import pytest

import claims
import coarse_graining as cg
import synthetic
import vanedem_data as vd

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


# ---------------------------------------------- a wall layer that slips on the next (issue 13)

FIELD = synthetic.WallSlipField()


def fitted_shear(levels_in_R, field=FIELD):
    """∂Vx/∂y of the least-squares plane over whole lattice levels of the field, from the
    formula: with x and z uncorrelated with y, the fit's ∂Vx/∂y is Cov(y, Vx)/Var(y) =
    dvx_dy + slip Cov(y, u)/Var(y), u = 1 above the wall layer. With the wall layer at y_w
    (a share q of the beads) and m equally spaced levels above it (step s, mean ȳ, variance
    σ² = s² (m² − 1)/12): Cov(y, u) = q (1 − q)(ȳ − y_w), Var(y) = q (1 − q)(ȳ − y_w)² +
    (1 − q) σ²; without the wall layer, dvx_dy."""
    R = field.radius
    levels = np.sort(np.asarray(levels_in_R, dtype=float))
    if field.wall_y_in_R not in levels:
        return field.dvx_dy
    m = len(levels) - 1
    q = 1 / (m + 1)
    mean_above = (field.upper_first_in_R + (m - 1) * field.upper_step_in_R / 2) * R
    var_above = (field.upper_step_in_R * R) ** 2 * (m * m - 1) / 12
    gap = mean_above - field.wall_y_in_R * R
    cov = q * (1 - q) * gap
    var = q * (1 - q) * gap**2 + (1 - q) * var_above
    return field.dvx_dy + field.slip * cov / var


def levels_in_window(y_c, window, field=FIELD):
    """The lattice levels (in R) within ±window R of y_c (in R)."""
    return [y for y in field.levels_in_R if abs(y - y_c) <= window]


def wall_slip_fields(method):
    pos = FIELD.positions()
    vel = FIELD.velocities(pos)
    layers = np.array(cg.LAYER_Y) * R
    return cg.slab_fields(pos, vel, np.ones(len(pos), bool), FIELD.x0_in_R * R, layers, R,
                          method)


@pytest.mark.parametrize("y_c, window", [(3, 1.9), (3, 2.0), (5, 2.0), (7, 2.0), (5, 2.5)])
def test_a_window_clear_of_the_wall_layer_gives_the_shear_above_it(y_c, window):
    # the wall layer (y = 0.98 R) lies under y_c − window: the window holds the linear part only
    assert FIELD.wall_y_in_R < y_c - window
    fields = wall_slip_fields(cg.Method(cg.LAYERS, window))
    i = cg.LAYER_Y.index(y_c)
    assert fields["dVx_dy"][i] == pytest.approx(FIELD.dvx_dy, rel=1e-9)
    assert fields["dVx_dx"][i] == pytest.approx(FIELD.dvx_dx, rel=1e-9)
    assert fields["dVy_dy"][i] == pytest.approx(FIELD.dvy_dy, rel=1e-9)


@pytest.mark.parametrize("y_c, window, levels_above", [(1, 2.0, 1), (1, 2.5, 2), (3, 2.1, 5),
                                                        (3, 2.25, 5)])
def test_a_window_through_the_wall_layer_takes_the_slip_for_shear(y_c, window, levels_above):
    levels = levels_in_window(y_c, window)
    assert FIELD.wall_y_in_R in levels and len(levels) == levels_above + 1
    fields = wall_slip_fields(cg.Method(cg.LAYERS, window))
    i = cg.LAYER_Y.index(y_c)
    expected = fitted_shear(levels)
    if levels_above == 1:   # two levels: the difference quotient across the gap
        gap = (FIELD.upper_first_in_R - FIELD.wall_y_in_R) * R
        assert expected == pytest.approx(FIELD.dvx_dy + FIELD.slip / gap, rel=1e-12)
    assert expected > 2 * FIELD.dvx_dy
    assert fields["dVx_dy"][i] == pytest.approx(expected, rel=1e-9)
    assert fields["dVx_dx"][i] == pytest.approx(FIELD.dvx_dx, rel=1e-9)   # no slip in x


def test_one_plane_over_the_depth_spreads_the_slip_over_the_depth():
    fields = wall_slip_fields(cg.Method(cg.DEPTH, None))
    expected = fitted_shear(FIELD.levels_in_R)
    assert FIELD.dvx_dy < expected < fitted_shear(levels_in_window(1, 2.0))
    np.testing.assert_allclose(fields["dVx_dy"], expected, rtol=1e-9)
    np.testing.assert_allclose(fields["dVx_dx"], FIELD.dvx_dx, rtol=1e-9)
    np.testing.assert_allclose(fields["dVy_dy"], FIELD.dvy_dy, rtol=1e-9)


def test_method_takes_a_window_with_the_layer_fits_only():
    with pytest.raises(ValueError):
        cg.Method(cg.DEPTH, 2.0)
    with pytest.raises(ValueError):
        cg.Method(cg.LAYERS, None)
    with pytest.raises(ValueError):
        cg.Method("slab", 2.0)


def test_inertial_numbers_of_the_wall_slip_field():
    # Eqs. 2, 6 with the gradients above, Vx the slab's mean (the x part averages out on the
    # centred lattice) and h the top level + R
    fields = wall_slip_fields(cg.DEFAULT)
    got = cg.inertial_numbers(fields, FIELD.x0_in_R * R, np.array(cg.LAYER_Y) * R, OMEGA, R)
    levels = FIELD.levels_in_R
    vx = (FIELD.vx0 + FIELD.dvx_dy * (levels.mean() - FIELD.wall_y_in_R) * R
          + FIELD.slip * (len(levels) - 1) / len(levels))
    h = (levels.max() + 1) * R
    assert fields["Vx"][0] == pytest.approx(vx, rel=1e-12)
    assert fields["h"][0] == pytest.approx(h, rel=1e-12)
    for i, y_c in enumerate(cg.LAYER_Y):
        shear = fitted_shear(levels_in_window(y_c, cg.LAYER_WINDOW))
        depth = h - y_c * R
        assert got["I"][i] == pytest.approx(
            shear * R * math.sqrt(math.pi / (3 * OMEGA * vx * depth)), rel=1e-9)
        assert got["J"][i] == pytest.approx(
            FIELD.dvy_dy * R * math.sqrt(math.pi / (3 * FIELD.x0_in_R * R * OMEGA**2 * depth)),
            rel=1e-9)
        assert got["Jp"][i] == pytest.approx(
            FIELD.dvx_dx * R * math.sqrt(math.pi / (3 * OMEGA * vx * depth)), rel=1e-9)


THETAS = (0.0, 0.6, 1.2, 1.8, 2.4)   # Ωt (rad) of the snapshots; the field reversed at 0.6


@pytest.fixture(scope="module")
def wall_slip_run(tmp_path_factory):
    path = tmp_path_factory.mktemp("wall_slip") / "run.h5"
    synthetic.write_wall_slip_run(path, FIELD, THETAS, OMEGA, reversed_at=(1,))
    return vd.RunData(path)


def test_ratio_of_the_layer_averaged_and_the_whole_depth_gradients(wall_slip_run):
    # (∂Vx/∂x)/(∂Vx/∂y), ∂Vx/∂y the mean of the four layer fits, or the one plane's
    layer_shears = [fitted_shear(levels_in_window(y_c, cg.LAYER_WINDOW)) for y_c in cg.LAYER_Y]
    cases = {cg.Method(with_t0=False, passage=(1.0, math.inf)): np.mean(layer_shears),
             cg.Method(cg.DEPTH, None, with_t0=False, passage=(1.0, math.inf)):
                 fitted_shear(FIELD.levels_in_R)}
    for method, shear in cases.items():
        ratio, traction, fitted = claims.gradient_ratio([(None, wall_slip_run)], method)
        assert fitted == pytest.approx(shear, rel=1e-9), method.label
        assert traction == pytest.approx(FIELD.dvx_dx, rel=1e-9), method.label
        assert ratio == pytest.approx(FIELD.dvx_dx / shear, rel=1e-9), method.label


def test_reading_choices_select_the_snapshots_and_the_sign(wall_slip_run):
    history = cg.inertial_history(wall_slip_run)
    np.testing.assert_allclose(history["theta"], THETAS, rtol=1e-12)
    # t = 0: at rest in the lab frame, Vx = Ωy in the vane frame, so ∂Vx/∂y = Ω, ∂Vx/∂x = 0
    levels = FIELD.levels_in_R
    h, vx0 = (levels.max() + 1) * R, OMEGA * levels.mean() * R
    for i, y_c in enumerate(cg.LAYER_Y):
        assert history["dVx_dy"][0, i] == pytest.approx(OMEGA, rel=1e-9)
        assert history["dVx_dx"][0, i] == pytest.approx(0, abs=1e-9)
        assert history["I"][0, i] == pytest.approx(
            OMEGA * R * math.sqrt(math.pi / (3 * OMEGA * vx0 * (h - y_c * R))), rel=1e-9)
    ratio, _, _ = cg.traction_shear_ratio(cg.ensemble_inertial([(None, wall_slip_run)]))
    assert ratio[0] == pytest.approx(0, abs=1e-9)
    # the reversed snapshot has the signed I of the others' sign turned, |I| keeps it
    signed = history["I"]
    assert np.all(signed[1] < 0) and np.all(signed[2:] > 0)
    absolute = cg.inertial_history(wall_slip_run, cg.Method(absolute_I=True))["I"]
    np.testing.assert_allclose(absolute[1], -signed[1], rtol=1e-12)
    np.testing.assert_allclose(absolute[2:], signed[2:], rtol=1e-12)
    later = cg.inertial_history(wall_slip_run, cg.Method(with_t0=False))
    np.testing.assert_allclose(later["theta"], THETAS[1:], rtol=1e-12)
    np.testing.assert_allclose(later["I"], signed[1:], rtol=1e-12)
    mid = cg.inertial_history(wall_slip_run, cg.Method(passage=cg.MID_PASSAGE))
    np.testing.assert_allclose(mid["theta"], [1.2, 1.8], rtol=1e-12)
    np.testing.assert_allclose(mid["I"], signed[2:4], rtol=1e-12)


def test_the_choices_of_the_claims():
    # C8: 5 windows × signed or |I| × with or without t = 0; C9: 5 windows and the depth
    # plane × (whole record with t = 0, without, mid-passage); each choice once
    c8, c9 = cg.inertial_methods(), cg.ratio_methods()
    assert len(set(c8)) == len(c8) == 20 and len(set(c9)) == len(c9) == 18
    assert cg.DEFAULT in c8 and cg.DEFAULT in c9
    assert {m.window for m in c8} == set(cg.WINDOWS) == {1.5, 1.75, 2.0, 2.25, 2.5}
    assert sum(m.gradient == cg.DEPTH for m in c9) == 3
    assert sum(m.passage == cg.MID_PASSAGE for m in c9) == 6
    assert len({m.label for m in c8 + c9}) == len(set(c8 + c9))
