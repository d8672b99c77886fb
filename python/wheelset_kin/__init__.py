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
    batch_pairs,
    batch_row,
    batch_settings,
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
    "batch_pairs",
    "batch_row",
    "batch_settings",
    "batch",
]

InputError.__module__ = "wheelset_kin"
ComputationError.__module__ = "wheelset_kin"


def _batch_row_task(pair, analyses, smoothing, rtol):
    """One pair's row (a Dask task: imported by name on the worker)."""
    from . import _core

    return _core.batch_row(pair, analyses=analyses, smoothing=smoothing, rtol=rtol)


def batch(
    manifest=None,
    client=None,
    *,
    wheels=None,
    rails=None,
    pairing="cross",
    analyses="all",
    gauge=1.435,
    inclination=40.0,
    flange_back=1.360,
    radius=0.460,
    smoothing=None,
    rtol=1e-10,
    jobs=None,
):
    """Runs a fleet of wheel/rail pairs: the rows of ``wheelset-kin batch`` (``summary.jsonl``).

    The pairs come from ``manifest`` (the CLI's manifest CSV: ``wheel``, ``rail`` and the
    optional columns ``id``, ``gauge``, ``inclination``, ``flange_back``, ``radius``,
    ``wheel_right``, ``rail_right``, ``chainage_m``, ``mileage_km``; relative paths from its
    folder), or from two file patterns ``wheels`` and ``rails`` (``pairing`` "cross": every wheel
    with every rail; "zip": the i-th with the i-th).

    Where they run:

    - ``client`` a ``distributed.Client``: one task per pair on its workers (they must import
      ``wheelset_kin`` and read the profile files at the same paths);
    - else on ``jobs`` threads (default: all cores; the computation releases the GIL), serially
      with ``jobs=1``.

    Settings in SI units, as the CLI's defaults of the columns left out: ``gauge``,
    ``flange_back``, ``radius`` [m]; ``inclination`` N of 1:N (0: the rail file is already
    inclined); ``smoothing`` [m] (default: the single run's rule); ``rtol`` (CVODE);
    ``analyses`` "all" (EN 15302 and exact 3D), "en15302" or "exact3d".

    Returns the rows in the manifest's order, each a dict equal to the CLI's row of that pair
    (keys with their units: ``_mm``, ``_m``): ``status`` "ok" or "error" with ``message`` (a bad
    file is an error row, not an exception), ``nominal``, ``conicity`` at 1 ... 6 mm, ``jumps``,
    ``flange_contact_from_mm``, ``warnings``. Raises :class:`InputError` for a manifest that
    cannot be read (naming its line) or bad settings.
    """
    from . import _core

    pairs = _core.batch_pairs(
        manifest,
        wheels=wheels,
        rails=rails,
        pairing=pairing,
        gauge=gauge,
        inclination=inclination,
        flange_back=flange_back,
        radius=radius,
    )
    settings = dict(analyses=analyses, smoothing=smoothing, rtol=rtol)
    _core.batch_settings(**settings)  # checked here, before any task runs
    if client is not None:
        futures = client.map(
            _batch_row_task,
            pairs,
            analyses=analyses,
            smoothing=smoothing,
            rtol=rtol,
            pure=False,
            key=["wheelset-kin-batch-" + str(p["index"]) for p in pairs],
        )
        rows = client.gather(futures)
    elif jobs == 1:
        rows = [_core.batch_row(p, **settings) for p in pairs]
    else:
        import concurrent.futures
        import os

        workers = jobs or os.cpu_count() or 1
        with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as pool:
            rows = list(pool.map(lambda p: _core.batch_row(p, **settings), pairs))
    return sorted(rows, key=lambda r: r["index"])
