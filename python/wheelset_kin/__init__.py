"""wheelset_kin: exact wheel/rail contact kinematics of a railway wheelset, from Python.

The C++ library wheelset-kin (header-only, ``include/wheelset/``) bound with pybind11, numpy in
and numpy out. Units are SI everywhere, in and out: metres and radians (rates per unit spin rate,
time as the spin angle in radians). The one exception is :func:`analyse`, which returns the CLI's
JSON document, whose keys name their units (``_mm``, ``_m``, ``_rad``).

Conventions (README, "Conventions"): wheel profiles F(s) with s from the taping line toward the
field side; rail profiles z(y) with y toward the field side, z up; in tables (contact functions,
EN 15302 delta r) y > 0 moves the wheelset toward the RIGHT rail and delta r = r_right - r_left;
per-side arrays have shape (n, 2), left first. The raw ContactSolver and the orbits use the
paper's frame (y toward +e2, the left rail).

Errors: :class:`InputError` (a ``ValueError``) for what the caller gave, :class:`ComputationError`
(a ``RuntimeError``) for a computation that failed, with the library's messages. The heavy calls
release the GIL, so threads run them in parallel.
"""

from ._core import (
    __version__,
    InputError,
    ComputationError,
    Profile,
    read_profile,
    parse_profile,
    StandardProfile,
    standard_profile,
    standard_profile_names,
    s1002_family,
    gv140,
    Curve,
    TrackSetup,
    Track,
    CentredContact,
    centred_contact,
    ContactGeometry,
    ContactSolver,
    ContactFunctions,
    delta_r,
    equivalent_conicity,
    linear_kinematics,
    TaylorCoefficients,
    taylor_coefficients,
    validity_radius,
    orbit,
    backbone,
    analyse,
)

__all__ = [
    "__version__",
    "InputError",
    "ComputationError",
    "Profile",
    "read_profile",
    "parse_profile",
    "StandardProfile",
    "standard_profile",
    "standard_profile_names",
    "s1002_family",
    "gv140",
    "Curve",
    "TrackSetup",
    "Track",
    "CentredContact",
    "centred_contact",
    "ContactGeometry",
    "ContactSolver",
    "ContactFunctions",
    "delta_r",
    "equivalent_conicity",
    "linear_kinematics",
    "TaylorCoefficients",
    "taylor_coefficients",
    "validity_radius",
    "orbit",
    "backbone",
    "analyse",
    "batch",
]

InputError.__module__ = "wheelset_kin"
ComputationError.__module__ = "wheelset_kin"


def batch(manifest, client=None):
    """Runs a fleet of wheel/rail pairs (issue 18, section 2): NOT WRITTEN YET.

    The place of ``wheelset_kin.batch(manifest, client=None)``: the pairs of a batch manifest
    run serially, on threads, or on a Dask client's workers, returning the rows of the CLI's
    batch (``summary.jsonl``). It waits for the CLI's batch mode (src/batch.*).
    """
    raise NotImplementedError(
        "wheelset_kin.batch() is not available yet: it needs the CLI's batch mode (issue 18, "
        "section 2)"
    )
