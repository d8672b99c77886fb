"""The centred contact, the contact solver, contact functions and the EN 15302 delta r, against
closed forms (docs/theory.md, tests/unit/test_track.cpp) and second methods."""

import math

import numpy as np
import pytest

import wheelset_kin as wk

H, R, R0 = 0.05, 0.3, 0.46  # cone conicity, rail crown radius [m], nominal wheel radius [m]


def crown_track(h=H):
    """A cone F(s) = -h s on an un-inclined R300 crown whose apex is under the taping line."""
    setup = wk.TrackSetup(rail_inclination=0.0, rail_origin_lateral=0.75)
    return wk.Track(
        wk.Curve.line(0.0, -h, -0.07, 0.06, "cone"),
        wk.Curve.arc(0.0, -R, -R, -0.03, 0.03, "crown"),
        setup,
    )


def test_cylinder_on_crown_rolls_on_the_nominal_radius():
    c = wk.centred_contact(crown_track(h=0.0))
    assert c.rolling_radius == pytest.approx(R0, abs=1e-12)
    assert c.semi_gauge == pytest.approx(0.75, abs=1e-12)


def test_cone_on_crown_closed_form():
    # The cone touches where the crown's slope is h: w = -h R / sqrt(1 + h^2) from the apex;
    # r = r0 - h w; c2r = -(1 + h^2)^(3/2) / R (tests/unit/test_track.cpp).
    c = wk.centred_contact(crown_track())
    root = math.sqrt(1 + H * H)
    w = -H * R / root
    assert c.semi_gauge == pytest.approx(0.75 + w, abs=1e-12)
    assert c.wheel_s == pytest.approx(w, abs=1e-12)
    assert c.rolling_radius == pytest.approx(R0 - H * w, abs=1e-12)
    assert c.conicity == pytest.approx(H, abs=1e-12)
    assert c.rail_c[2] == pytest.approx(-(root**3) / R, rel=1e-9)
    assert c.wheel_c[2] == pytest.approx(0.0, abs=1e-14)
    assert c.other_minima == [] and c.warnings == []


def test_s1002_uic60_centred_contact_is_the_minimum_of_a_brute_force_gap(s1002_uic60,
                                                                         s1002_uic60_contact):
    # A second method: the lowest point of the gap -R(q) - Z_rail(q) on a dense numpy grid.
    t, c = s1002_uic60, s1002_uic60_contact
    lo, hi = t.overlap
    q = np.linspace(lo, hi, 200001)
    gap = -t.wheel_radius(q) - t.rail(q)
    assert q[np.argmin(gap)] == pytest.approx(c.semi_gauge, abs=2 * (hi - lo) / 200000)
    assert c.rolling_radius == pytest.approx(float(t.wheel_radius(c.semi_gauge)), abs=1e-15)
    # Tangency: the wheel's slope equals the rail's at the contact, and it is h.
    assert -float(t.wheel_radius(c.semi_gauge, 1)) == pytest.approx(c.conicity, rel=1e-9)
    assert float(t.rail(c.semi_gauge, 1)) == pytest.approx(c.conicity, rel=1e-6)


def test_solver_holonomic_constraint_of_the_knife_edge(knife_edge):
    # dy/dtheta = (d - h r)/h for any pair (docs/theory.md); on the knife edge it is exact.
    r, d, h = 0.46, 0.75, 0.05
    s = wk.ContactSolver(knife_edge)
    poses = s.solve(0.0, np.array([1e-6, 1e-5, 1e-4]))
    assert poses["ok"].all()
    np.testing.assert_allclose(poses["lateral"] / poses["roll"], (d - h * r) / h, rtol=1e-6)
    # The inverse problem at the lateral positions found gives back the roll (a second route).
    back = s.solve_at_lateral(poses["lateral"], 0.0)
    np.testing.assert_allclose(back["roll"], poses["roll"], rtol=1e-10)
    assert poses["chi"].shape == (3, 2) and poses["X"].shape == (3, 10)


def test_rolling_delta_r_slope_of_the_knife_edge(knife_edge):
    # The rolling wheelset on a knife edge: delta r slope lambda = h / (1 - r h / d).
    r, d, h = 0.46, 0.75, 0.05
    table = wk.ContactFunctions(knife_edge).table(1e-3, 1e-5)
    assert table["stopped"] == ""
    y = table["lateral"]
    small = (np.abs(y) > 0) & (np.abs(y) <= 1e-4)
    np.testing.assert_allclose(table["delta_r"][small] / (2 * y[small]), h / (1 - r * h / d),
                               rtol=1e-5)
    np.testing.assert_array_equal(
        table["delta_r"], table["rolling_radius"][:, 1] - table["rolling_radius"][:, 0])


def test_poses_agree_with_the_table(s1002_uic60, s1002_uic60_contact):
    f = wk.ContactFunctions(s1002_uic60, s1002_uic60_contact)
    table = f.table(0.003, 1e-4)
    assert len(table["jumps"]) >= 1 and table["jumps"][0]["side"] in ("left", "right")
    y = np.array([-2e-3, 1e-3, 2.5e-3])
    poses = f.at_poses(y, 0.0)
    for k, yk in enumerate(y):
        i = int(np.argmin(np.abs(table["lateral"] - yk)))
        assert table["lateral"][i] == pytest.approx(yk, abs=1e-12)
        assert poses["rolling_radius"][k] == pytest.approx(table["rolling_radius"][i], abs=1e-9)
        assert poses["roll"][k] == pytest.approx(table["roll"][i], abs=1e-9)
    assert len(poses["jumps"]) == 3


def test_pose_beyond_the_flange_raises_computation_error(s1002_uic60, s1002_uic60_contact):
    f = wk.ContactFunctions(s1002_uic60, s1002_uic60_contact)
    # The flange tip rides over the rail head up to y = 53.7 mm; beyond, no point of the wheel
    # touches the rail.
    with pytest.raises(wk.ComputationError, match="contact at y = 60.000000 mm.*no contact") as info:
        f.at_poses(0.06)
    assert isinstance(info.value, RuntimeError)


def test_en15302_delta_r_of_a_cone_on_a_crown_is_2hy():
    # Without roll the cone touches the crown where the crown's slope is h, wherever the wheel
    # is: delta r = 2 h y exactly (docs/theory.md).
    t = crown_track()
    dr = wk.delta_r(t, y_max=0.005, step=5e-4)
    np.testing.assert_allclose(dr["delta_r"], 2 * H * dr["y"], atol=1e-12)
    assert dr["jumps"] == []
    assert dr["wheel_s"].shape == (len(dr["y"]), 2)
    c = wk.equivalent_conicity(dr["y"], dr["delta_r"], [1e-3, 3e-3])
    np.testing.assert_allclose(c["nonlinear"], H, rtol=1e-5)
    np.testing.assert_allclose(c["regression"], H, rtol=1e-9)
