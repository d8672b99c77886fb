"""Profiles: reading files, the standard profiles, splines with derivatives on numpy arrays."""

import numpy as np
import pytest

import wheelset_kin as wk


def read_mm_columns(path):
    """The two numeric columns of a bundled CSV (mm), read without the library."""
    rows = []
    for line in open(path):
        line = line.split("#")[0].strip()
        if not line:
            continue
        try:
            rows.append([float(v) for v in line.replace(";", ",").split(",")[:2]])
        except ValueError:
            continue  # the header line
    return np.array(rows)


def test_csv_points_are_the_files_numbers_in_metres(profile_dir):
    p = wk.read_profile(str(profile_dir / "S1002.csv"), kind="wheel")
    mm = read_mm_columns(profile_dir / "S1002.csv")
    assert p.kind == "wheel" and p.format == "CSV"
    assert len(p) == len(mm)
    np.testing.assert_allclose(p.lateral, mm[:, 0] * 1e-3, rtol=1e-15, atol=0)
    np.testing.assert_allclose(p.vertical, mm[:, 1] * 1e-3, rtol=1e-15, atol=0)
    assert any("CSV" in n for n in p.notes)


def test_breaks_line_is_read(profile_dir):
    path = profile_dir / "60E2.csv"
    line = next(l for l in open(path) if l.startswith("# breaks:"))
    expected = [float(v) * 1e-3 for v in line.split(":", 1)[1].split(",")]
    p = wk.read_profile(str(path), kind="rail")
    np.testing.assert_allclose(p.breaks, expected, rtol=1e-15)


def test_malformed_csv_raises_input_error_naming_file_and_line(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("s_mm,F_mm\n0,0\n1,abc\n2,0.1\n")
    with pytest.raises(wk.InputError) as info:
        wk.read_profile(str(bad))
    assert isinstance(info.value, ValueError)
    assert str(bad) + ":3" in str(info.value)
    with pytest.raises(ValueError):  # also catchable as the built-in type
        wk.read_profile(str(tmp_path / "missing.csv"))


def test_60e1_crown_is_r300_and_s1002_passes_the_taping_line():
    # EN 13674-1: the 60E1 head's crown is an R300 arc, so z'' = -1/0.3 at its apex (y = 0).
    rail = wk.standard_profile("UIC60")
    assert rail.second_derivative(0.0) == pytest.approx(-1 / 0.3, rel=1e-12)
    assert rail.slope(0.0) == pytest.approx(0.0, abs=1e-12)
    # S1002 (EN 13715): F = 0 on the taping line (s = 0), by the definition of s and F.
    wheel = wk.standard_profile("S1002")
    assert abs(float(wheel.height(0.0))) < 1e-12
    assert "S1002" in wk.standard_profile_names()
    with pytest.raises(wk.InputError):
        wk.standard_profile("S1003")


def test_sampled_standard_profile_round_trips_through_the_spline():
    rail = wk.standard_profile("60E2")
    points = rail.sample(1e-4, with_breaks=True)
    assert len(points.breaks) > 0
    curve = points.curve()
    x = np.linspace(-0.02, 0.02, 101)
    np.testing.assert_allclose(curve(x), rail.height(x), atol=1e-9)


def test_exact_curve_is_the_definition_and_places_exactly():
    wheel, rail = wk.standard_profile("S1002"), wk.standard_profile("60E1")
    exact = wheel.exact_curve()
    assert exact.shape == "analytic"
    s = np.linspace(-0.06, 0.055, 117)
    np.testing.assert_allclose(exact(s), wheel.height(s), rtol=0, atol=1e-15)
    np.testing.assert_allclose(exact(s, 1), wheel.slope(s), rtol=1e-13, atol=1e-15)
    # against the spline of a 0.1 mm sampling, placed at 1:40 on the same track
    placed = wk.Track(exact, rail.exact_curve())
    sampled = wk.Track(wheel.sample(1e-4, with_breaks=True), rail.sample(1e-4, with_breaks=True))
    assert placed.rail.shape == "analytic"
    q = np.linspace(0.718, 0.78, 81)  # gauge face to field side
    np.testing.assert_allclose(placed.rail(q), sampled.rail(q), rtol=0, atol=1e-8)
    with pytest.raises(wk.InputError, match="leaves the profile"):
        wheel.exact_curve(lower=-0.08)


def test_family_is_in_metres():
    thin = wk.s1002_family(thickness=0.0285, height=0.028)
    assert thin.lower < -0.05 and thin.upper > 0.05
    with pytest.raises(wk.InputError, match="outside the EN 13715 family"):
        wk.s1002_family(thickness=28.5)  # millimetres by mistake


def test_spline_derivatives_match_finite_differences(profile_dir):
    curve = wk.read_profile(str(profile_dir / "S1002.csv")).curve()
    x = np.linspace(-0.02, 0.03, 37)
    h = 1e-5
    for order in range(1, 4):
        fd = (curve(x + h, order - 1) - curve(x - h, order - 1)) / (2 * h)
        scale = np.max(np.abs(curve(x, order)))
        np.testing.assert_allclose(curve(x, order), fd, atol=1e-4 * scale)
    d = curve.derivatives(x.reshape(37, 1), 5)
    assert d.shape == (37, 1, 5)
    for order in range(5):
        np.testing.assert_array_equal(d[:, 0, order], curve(x, order))


def test_arc_derivatives_are_the_circles():
    R = 0.3
    arc = wk.Curve.arc(0.0, -R, -R, -0.03, 0.03)
    x = np.linspace(-0.02, 0.02, 9)
    np.testing.assert_allclose(arc(x), -R + np.sqrt(R * R - x * x), atol=1e-15)
    np.testing.assert_allclose(arc(x, 1), -x / np.sqrt(R * R - x * x), rtol=1e-12)
    np.testing.assert_allclose(arc(x, 2), -R * R / (R * R - x * x) ** 1.5, rtol=1e-12)
    # The spline through points of the circle has its curvature.
    spline = wk.Curve.from_arrays(np.linspace(-0.03, 0.03, 601), arc(np.linspace(-0.03, 0.03, 601)))
    np.testing.assert_allclose(spline(x, 2), arc(x, 2), rtol=1e-6)
    assert spline.shape == "spline" and arc.shape == "arc"
