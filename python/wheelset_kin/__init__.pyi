"""Type stubs of wheelset_kin (the definitions are in _core.pyi). SI units: metres, radians."""

from typing import Any, Optional

from ._core import (
    __version__ as __version__,
    InputError as InputError,
    ComputationError as ComputationError,
    Profile as Profile,
    read_profile as read_profile,
    parse_profile as parse_profile,
    StandardProfile as StandardProfile,
    standard_profile as standard_profile,
    standard_profile_names as standard_profile_names,
    s1002_family as s1002_family,
    gv140 as gv140,
    Curve as Curve,
    TrackSetup as TrackSetup,
    Track as Track,
    CentredContact as CentredContact,
    centred_contact as centred_contact,
    ContactGeometry as ContactGeometry,
    ContactSolver as ContactSolver,
    ContactFunctions as ContactFunctions,
    delta_r as delta_r,
    equivalent_conicity as equivalent_conicity,
    linear_kinematics as linear_kinematics,
    TaylorCoefficients as TaylorCoefficients,
    taylor_coefficients as taylor_coefficients,
    validity_radius as validity_radius,
    orbit as orbit,
    backbone as backbone,
    analyse as analyse,
    batch_pairs as batch_pairs,
    batch_row as batch_row,
    batch_settings as batch_settings,
)

__all__: list[str]

def batch(
    manifest: Optional[str] = None,
    client: Optional[Any] = None,
    *,
    wheels: Optional[str] = None,
    rails: Optional[str] = None,
    pairing: str = "cross",
    analyses: str = "all",
    gauge: float = 1.435,
    inclination: float = 40.0,
    flange_back: float = 1.360,
    radius: float = 0.460,
    smoothing: Optional[float] = None,
    rtol: float = 1e-10,
    jobs: Optional[int] = None,
) -> list[dict[str, Any]]:
    """The rows of ``wheelset-kin batch`` (summary.jsonl), in the manifest's order: serially
    (jobs=1), on threads, or on a Dask client's workers (client). SI settings [m]."""
