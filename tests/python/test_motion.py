"""Linear kinematics, Taylor coefficients, orbits and the backbone: Klingel's closed form for a
cone on a knife edge, eq. (8) against automatic differentiation."""

import math

import numpy as np
import pytest

import wheelset_kin as wk

R, D, H = 0.46, 0.75, 0.05  # the knife-edge fixture: r, d [m], conicity


def test_orbit_wavelength_is_klingels(knife_edge):
    # Klingel: L = 2 pi sqrt(r d / h) for a cone on knife-edge rails. The 1 um crown moves eq. (8)
    # by 3.3e-8 and the amplitude dependence is below 3e-7 up to 3 mm.
    klingel = 2 * math.pi * math.sqrt(R * D / H)
    for amplitude in (1e-3, 3e-3):
        o = wk.orbit(knife_edge, amplitude)
        assert o["ok"], o["message"]
        assert o["wavelength"] == pytest.approx(klingel, rel=1e-6)
        assert o["frequency_ratio"] == pytest.approx(math.sqrt(H * R / D), rel=1e-6)
        assert o["equivalent_conicity"] == pytest.approx(H, rel=2e-6)
        assert o["closure_error"] < 1e-10
        traj = o["trajectory"]
        n = len(traj["time"])
        assert n > 10 and traj["chi"].shape == (n, 2)
        assert np.max(np.abs(traj["y"])) == pytest.approx(amplitude, rel=1e-6)
        # The spin angle of one period: Omega/omega = 2 pi / T.
        assert traj["time"][-1] == pytest.approx(o["period"], rel=1e-9)
        # Klingel's kinematics: the yaw rate is -tan(roll) cos(yaw) along the orbit
        # (tests/unit/test_integrator.cpp).
        np.testing.assert_allclose(traj["yaw_rate"], -np.tan(traj["roll"]) * np.cos(traj["yaw"]),
                                   atol=1e-9 * np.max(np.abs(traj["yaw_rate"])))


def test_half_period_orbit_is_klingels_too(knife_edge):
    # Half the integration by reversibility: the same wavelength (Klingel's closed form), and the
    # mirror check of a symmetric pair (y(T/2) = -A) in place of the closure.
    klingel = 2 * math.pi * math.sqrt(R * D / H)
    full = wk.orbit(knife_edge, 2e-3, trajectory=False)
    half = wk.orbit(knife_edge, 2e-3, trajectory=False, half_period=True)
    assert half["ok"] and half["by_reversibility"] and not full["by_reversibility"]
    assert half["wavelength"] == pytest.approx(klingel, rel=1e-6)
    assert half["frequency_ratio"] == pytest.approx(full["frequency_ratio"], rel=1e-9)
    assert half["closure_lateral"] < 1e-10
    assert half["steps"] < 0.6 * full["steps"]


def test_yaw_orbit_and_backbone(knife_edge):
    o = wk.orbit(knife_edge, 1e-3, kind="yaw", trajectory=False)
    assert o["ok"] and len(o["trajectory"]["time"]) == 0
    assert o["yaw_amplitude"] == pytest.approx(1e-3, rel=1e-9)
    b = wk.backbone(knife_edge, [5e-4, 1e-3, 2e-3])
    assert b["ok"].all()
    np.testing.assert_allclose(b["amplitude"], [5e-4, 1e-3, 2e-3])
    np.testing.assert_allclose(b["frequency_ratio"], math.sqrt(H * R / D), rtol=1e-6)
    single = wk.orbit(knife_edge, 2e-3, trajectory=False)
    assert b["wavelength"][2] == single["wavelength"]  # the same computation
    with pytest.raises(ValueError, match="kind"):
        wk.orbit(knife_edge, 1e-3, kind="pitch")


def test_taylor_linear_terms_are_the_closed_forms(knife_edge, s1002_uic60_contact):
    # b10 = h r / d (eq. 6, model notes), and sqrt(-a01 b10) is the corrected eq. (8).
    t = wk.taylor_coefficients(knife_edge)
    assert t.b10 == pytest.approx(H * R / D, rel=1e-12)
    assert t.frequency_ratio == pytest.approx(
        wk.linear_kinematics(knife_edge)["frequency_ratio"], rel=1e-12)
    assert t.yaw.shape == (6, 6) and t.yaw[0, 1] == t.a01
    assert t.symmetry_zero_size() < 1e-12
    g = s1002_uic60_contact.geometry()
    t = wk.taylor_coefficients(g)
    c = s1002_uic60_contact
    k = wk.linear_kinematics(c.rolling_radius, c.semi_gauge, c.conicity, c.wheel_c[2], c.rail_c[2])
    assert t.frequency_ratio == pytest.approx(k["frequency_ratio"], rel=1e-10)
    # Klingel's limit of eq. (8), sqrt(h r / d).
    assert k["klingel_frequency_ratio"] == pytest.approx(
        math.sqrt(c.conicity * c.rolling_radius / c.semi_gauge), rel=1e-15)
    assert wk.taylor_coefficients(g, order=5).order == 5
    with pytest.raises(wk.InputError, match="order must be 3 or 5"):
        wk.taylor_coefficients(g, order=4)


def test_validity_radius_of_s1002_uic60_ends_at_the_first_jump(s1002_uic60_contact):
    g = s1002_uic60_contact.geometry()
    v = wk.validity_radius(g, wk.taylor_coefficients(g))
    assert v["limit"] in ("accuracy", "contact jump") and v["warning"]
    assert 0 < v["lateral"] < 1e-3
