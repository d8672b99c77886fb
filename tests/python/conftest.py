"""Fixtures of the wheelset_kin tests: the bundled profiles and the S1002/UIC60 pair.

ctest sets PYTHONPATH to <build>/python and passes the paths through the environment:
WHEELSET_PROFILE_DIR (profiles/), WHEELSET_SHARED_DIR (../shared, reference data; optional),
WHEELSET_KIN_CLI (the wheelset-kin executable).
"""

import os
import pathlib

import pytest

import wheelset_kin as wk

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def profile_dir():
    return pathlib.Path(os.environ.get("WHEELSET_PROFILE_DIR", ROOT / "profiles"))


@pytest.fixture(scope="session")
def shared_dir():
    return pathlib.Path(os.environ.get("WHEELSET_SHARED_DIR", ROOT.parent / "shared"))


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("WHEELSET_KIN_CLI", str(ROOT / "build" / "apps" / "wheelset-kin"))
    if not os.path.exists(path):
        pytest.skip(f"no wheelset-kin executable at {path}")
    return path


@pytest.fixture(scope="session")
def s1002_uic60(profile_dir):
    """The bundled S1002 wheel on the bundled UIC60 rail at 1:40 (the README's pair)."""
    wheel = wk.read_profile(str(profile_dir / "S1002.csv"), kind="wheel")
    rail = wk.read_profile(str(profile_dir / "UIC60.csv"), kind="rail")
    return wk.Track(wheel, rail, wk.TrackSetup())


@pytest.fixture(scope="session")
def s1002_uic60_contact(s1002_uic60):
    return wk.centred_contact(s1002_uic60)


@pytest.fixture(scope="session")
def knife_edge():
    """Klingel's setting, the CLI's --local "r=0.46,d=0.75,h=0.05,rail=knife": a cone of
    conicity 0.05 on a knife-edge rail (a 1 um crown)."""
    return wk.ContactGeometry.from_spec("r=0.46,d=0.75,h=0.05,rail=knife")
