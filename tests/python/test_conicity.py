"""Equivalent conicity of a delta r table: closed forms and the EN 15302:2008 reference case E1."""

import math

import numpy as np
import pytest

import wheelset_kin as wk


def test_linear_delta_r_gives_its_conicity_by_every_method():
    # delta r = 2 lambda y: tan(gamma_e) = lambda by every method; Klingel's wavelength
    # L = 2 pi sqrt(e r0 / lambda), here for e r0 = 1 m^2.
    lam = 0.2
    y = np.arange(-100, 101) * 1e-4
    c = wk.equivalent_conicity(y, 2 * lam * y, [1e-3, 3e-3, 6e-3])
    np.testing.assert_allclose(c["nonlinear"], lam, atol=2e-6)
    np.testing.assert_allclose(c["regression"], lam, atol=1e-9)
    np.testing.assert_allclose(c["harmonic"], lam, atol=1e-9)
    np.testing.assert_allclose(c["y_plus"], [1e-3, 3e-3, 6e-3], atol=1e-12)
    np.testing.assert_allclose(c["wavelength_factor"], 2 * math.pi / math.sqrt(lam), rtol=1e-5)
    assert not c["extrapolated"].any()


def test_no_restoring_delta_r_is_an_input_error():
    y = np.linspace(-0.01, 0.01, 21)
    with pytest.raises(wk.InputError, match="no restoring zero crossing"):
        wk.equivalent_conicity(y, -0.1 * y, [1e-3])


def test_en15302_reference_case_e1(shared_dir):
    # EN 15302:2008 reference data: the standard's delta r table of case E1 (y = -6.8 ... 6.8 mm
    # in 0.1 mm steps) and its conicity; within 0.002 where the reference is smooth
    # (tests/validation/test_en15302_conicity.cpp).
    folder = shared_dir / "refdata" / "en15302-2008"
    if not folder.exists():
        pytest.skip(f"no EN 15302 reference data at {folder}")
    dr = np.loadtxt(folder / "dr_ce_E1.dat", usecols=0, ndmin=1)
    bench = np.loadtxt(folder / "dr_ce_E1_bench.dat")
    y = (-6.8 + 0.1 * np.arange(len(dr))) * 1e-3
    assert len(dr) == 137
    c = wk.equivalent_conicity(y, dr * 1e-3, bench[:, 0] * 1e-3)
    ref = bench[:, 1]
    inside = ~c["extrapolated"]
    smooth = np.zeros(len(ref), bool)
    smooth[1:-1] = (np.abs(ref[2:] - ref[1:-1]) < 0.01) & (np.abs(ref[1:-1] - ref[:-2]) < 0.01)
    assert inside.sum() > 40
    assert np.all(np.abs(c["nonlinear"] - ref)[inside] <= np.minimum(0.05, 0.5 * ref)[inside])
    assert np.max(np.abs(c["nonlinear"] - ref)[inside & smooth]) < 0.002
