"""analyse() against the CLI's JSON for the same input (the same computation: equal numbers)."""

import json
import math
import subprocess

import pytest

import wheelset_kin as wk


def compare(a, b, path=""):
    """Recursively equal, numbers to 1e-12 relative."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), path
        for k in a:
            compare(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            compare(x, y, f"{path}[{i}]")
    elif isinstance(a, float) or isinstance(b, float):
        assert math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-300), (path, a, b)
    else:
        assert a == b, (path, a, b)


def run_cli(cli, *args):
    out = subprocess.run([cli, "--format", "json", *args], capture_output=True, text=True,
                         check=True)
    return json.loads(out.stdout)


def test_analyse_equals_the_cli_json(cli, profile_dir):
    wheel, rail = str(profile_dir / "S1002.csv"), str(profile_dir / "UIC60.csv")
    expected = run_cli(cli, "--profile", wheel, "--rail", rail, "--amplitudes", "1,3",
                       "--inclination", "20", "--gauge", "1437")
    got = wk.analyse(wheel=wheel, rail=rail, amplitudes=[1e-3, 3e-3], inclination=20,
                     gauge=1.437)
    assert got["schema"] == "wheelset-kin/1"
    assert got["input"]["gauge_mm"] == pytest.approx(1437)
    compare(got, expected)


def test_analyse_local_equals_the_cli_json(cli):
    spec = "r=0.46,d=0.75,h=0.05,rail=knife"
    expected = run_cli(cli, "--local", spec, "--amplitudes", "1")
    got = wk.analyse(local=spec, amplitudes=[1e-3])
    compare(got, expected)
    # Klingel's wavelength 2 pi sqrt(r d / h) at 1 mm.
    klingel = 2 * math.pi * math.sqrt(0.46 * 0.75 / 0.05)
    assert got["backbone"][0]["wavelength_m"] == pytest.approx(klingel, rel=1e-6)


def test_analyse_errors(tmp_path, profile_dir):
    bad = tmp_path / "wheel.csv"
    bad.write_text("0,0\n1,x\n")
    with pytest.raises(wk.InputError, match="wheel.csv:2"):
        wk.analyse(wheel=str(bad), rail=str(profile_dir / "UIC60.csv"))
    with pytest.raises(wk.InputError, match="gauge"):  # millimetres by mistake
        wk.analyse(wheel=str(profile_dir / "S1002.csv"), rail=str(profile_dir / "UIC60.csv"),
                   gauge=1435)
    with pytest.raises(wk.InputError):
        wk.analyse(local="r=0.46,d=0.75")  # h is required
    with pytest.raises(wk.InputError, match="wheel= and rail="):
        wk.analyse(wheel=str(profile_dir / "S1002.csv"))
