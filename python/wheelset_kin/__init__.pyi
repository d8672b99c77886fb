"""Type stubs of wheelset_kin (the definitions are in _core.pyi). SI units: metres, radians."""

from typing import Any, NoReturn, Optional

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
)

__all__: list[str]

def batch(manifest: Any, client: Optional[Any] = None) -> NoReturn:
    """Not written yet (issue 18, section 2): raises NotImplementedError."""
