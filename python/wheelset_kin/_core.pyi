"""Type stubs of wheelset_kin._core (the pybind11 extension). SI units: metres, radians."""

from typing import Any, Literal, Optional, Sequence, Tuple, overload

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]
Side = Literal["left", "right"]
Kind = Literal["wheel", "rail"]
Format = Literal["csv", "simpack", "miniprof", "gensys", "vampire"]

class InputError(ValueError):
    """What the caller gave is wrong (a file, a line, a value, a set-up)."""

class ComputationError(RuntimeError):
    """A computation failed that the input did not make fail."""

# --- profiles ---------------------------------------------------------------------------------

class Profile:
    """A sampled profile: lateral -> vertical [m], its breaks [m] and the reader's notes."""

    def __init__(
        self,
        lateral: ArrayLike,
        vertical: ArrayLike,
        breaks: Optional[ArrayLike] = None,
        source: str = "",
        kind: Optional[Kind] = None,
    ) -> None: ...
    @property
    def lateral(self) -> FloatArray:
        """Lateral coordinates [m]."""
    @property
    def vertical(self) -> FloatArray:
        """Vertical coordinates [m]."""
    @property
    def breaks(self) -> FloatArray:
        """Lateral positions [m] where the curve is only C1."""
    @property
    def lines(self) -> npt.NDArray[np.int32]: ...
    @property
    def source(self) -> str: ...
    @property
    def kind(self) -> Optional[Kind]: ...
    @property
    def format(self) -> str: ...
    @property
    def notes(self) -> list[str]: ...
    def __len__(self) -> int: ...
    def curve(self, smoothing: float = 0.0) -> Curve:
        """The spline through the points; smoothing: a filter wavelength [m] (0: none)."""

def read_profile(path: str, kind: Optional[Kind] = None, format: Optional[Format] = None) -> Profile:
    """Reads a profile file in any supported format; points in metres. Raises InputError."""

def parse_profile(
    text: str, source: str = "<text>", kind: Optional[Kind] = None, format: Optional[Format] = None
) -> Profile:
    """Parses the text of a profile file; points in metres. Raises InputError."""

class StandardProfile:
    """A standard profile from its analytic definition; metres."""

    @property
    def name(self) -> str: ...
    @property
    def lower(self) -> float: ...
    @property
    def upper(self) -> float: ...
    @property
    def junctions(self) -> FloatArray: ...
    @property
    def curvature_breaks(self) -> FloatArray: ...
    def height(self, lateral: ArrayLike) -> FloatArray:
        """Exact height [m] at lateral [m]; NaN outside the domain."""
    def slope(self, lateral: ArrayLike) -> FloatArray:
        """Exact first derivative at lateral [m]."""
    def second_derivative(self, lateral: ArrayLike) -> FloatArray:
        """Exact second derivative [1/m] at lateral [m]."""
    def sample(self, step: float = 1e-4, with_breaks: bool = False) -> Profile:
        """Points at most `step` [m] apart along the curve."""
    def exact_curve(self, lower: Optional[float] = None, upper: Optional[float] = None) -> Curve:
        """The profile as a Curve evaluated exactly from its sections (no sampling)."""

def standard_profile(name: str) -> StandardProfile:
    """S1002, S1002-published, 60E1 (UIC60), 60E1-10.228, 54E1, 60E2, EN15302-A/B/H/I/C,
    EN15302-rail-A."""

def standard_profile_names() -> list[str]: ...
def s1002_family(thickness: float = 0.0325, height: float = 0.028, published: bool = False) -> StandardProfile:
    """EN 13715 S1002 for flange thickness e and height h [m]."""

def gv140(thickness: float = 0.0325, height: float = 0.028) -> StandardProfile:
    """EN 13715 GV 1/40 for flange thickness e and height h [m]."""

class Curve:
    """A profile curve z(x) [m] with derivatives to the 4th."""

    @staticmethod
    def from_points(profile: Profile, smoothing: float = 0.0) -> Curve: ...
    @staticmethod
    def from_arrays(
        lateral: ArrayLike, vertical: ArrayLike, breaks: Optional[ArrayLike] = None, name: str = "points"
    ) -> Curve: ...
    @staticmethod
    def line(value_at_zero: float, slope: float, lower: float, upper: float, name: str = "line") -> Curve: ...
    @staticmethod
    def arc(
        centre_x: float, centre_z: float, radius: float, lower: float, upper: float, name: str = "arc"
    ) -> Curve: ...
    @staticmethod
    def arc_through_origin(slope: float, radius: float, lower: float, upper: float, name: str = "arc") -> Curve: ...
    @staticmethod
    def taylor(c: Sequence[float], lower: float, upper: float, name: str = "taylor") -> Curve: ...
    def __call__(self, x: ArrayLike, derivative: int = 0) -> FloatArray:
        """Value [m] or derivative of that order at x [m]."""
    def derivatives(self, x: ArrayLike, count: int = 5) -> FloatArray:
        """Value and derivatives 1 ... count-1: shape x.shape + (count,)."""
    def shifted(self, dx: float, dz: float) -> Curve: ...
    @property
    def lower(self) -> float: ...
    @property
    def upper(self) -> float: ...
    @property
    def name(self) -> str: ...
    @property
    def shape(self) -> Literal["spline", "line", "arc", "taylor"]: ...

# --- track, centred contact -------------------------------------------------------------------

class TrackSetup:
    """Gauge, flange-back, radii [m]; rail_inclination: tan of the rail cant (1/40)."""

    gauge: float
    gauge_measuring_depth: float
    rail_inclination: float
    flange_back: float
    back_to_taping_line: float
    nominal_radius: float
    rail_origin_lateral: Optional[float]
    max_rail_slope: float
    def __init__(
        self,
        *,
        gauge: float = 1.435,
        rail_inclination: float = 0.025,
        flange_back: float = 1.360,
        nominal_radius: float = 0.460,
        back_to_taping_line: float = 0.070,
        gauge_measuring_depth: float = 0.014,
        rail_origin_lateral: Optional[float] = None,
        max_rail_slope: float = 10.0,
    ) -> None: ...
    @property
    def taping_line(self) -> float: ...

class Track:
    """Wheel and rail placed on the track (side frame, metres)."""

    @overload
    def __init__(self, wheel: Curve, rail: Curve, setup: TrackSetup = ...) -> None: ...
    @overload
    def __init__(self, wheel: Profile, rail: Profile, setup: TrackSetup = ...) -> None: ...
    @property
    def setup(self) -> TrackSetup: ...
    @property
    def wheel_profile(self) -> Curve: ...
    @property
    def rail(self) -> Curve: ...
    @property
    def taping_line(self) -> float: ...
    @property
    def rail_cant(self) -> float: ...
    @property
    def gauge_point(self) -> float: ...
    @property
    def overlap(self) -> Tuple[float, float]: ...
    def wheel_radius(self, q: ArrayLike, order: int = 0) -> FloatArray: ...

class CentredContact:
    """The centred contact: r, d, h and the local functions (SI)."""

    rolling_radius: float
    semi_gauge: float
    conicity: float
    contact_angle: float
    wheel_s: float
    rail_y: float
    rail_z: float
    axle_height: float
    slope_mismatch: float
    global_search_disagreement: float
    warnings: list[str]
    @property
    def wheel_c(self) -> FloatArray: ...
    @property
    def rail_c(self) -> FloatArray: ...
    @property
    def other_minima(self) -> list[Tuple[float, float]]: ...
    def geometry(self) -> ContactGeometry: ...

def centred_contact(track: Track, scan_step: float = 1e-5) -> CentredContact: ...

# --- contact ----------------------------------------------------------------------------------

class ContactGeometry:
    """The paper's local geometry: r, d [m] and c_w, c_r per side."""

    r: float
    d: float
    @staticmethod
    def local(r: float, d: float, wheel: Curve, rail: Curve) -> ContactGeometry: ...
    @staticmethod
    def from_spec(spec: str) -> ContactGeometry:
        """The CLI's --local specification (SI). Raises InputError."""
    def wheel_function(self, chi: ArrayLike, derivative: int = 0, side: Side = "left") -> FloatArray: ...
    def rail_function(self, gamma: ArrayLike, derivative: int = 0, side: Side = "left") -> FloatArray: ...

class ContactSolver:
    """Newton on the ten contact equations; the paper's frame (y toward the left rail)."""

    def __init__(self, geometry: ContactGeometry, tolerance: float = 1e-12, max_iterations: int = 40) -> None: ...
    @property
    def geometry(self) -> ContactGeometry: ...
    def solve(self, yaw: ArrayLike, roll: ArrayLike, continuation: bool = True) -> dict[str, Any]:
        """Given yaw, roll [rad]: dict of arrays yaw, roll, lateral, vertical, chi, delta, xi,
        gamma (n, 2), X (n, 10), ok, status, iterations, residual."""
    def solve_at_lateral(self, lateral: ArrayLike, yaw: ArrayLike, continuation: bool = True) -> dict[str, Any]:
        """Given lateral y [m] (toward +e2) and yaw [rad]: the same dict as solve()."""

class ContactFunctions:
    """Contact functions of a rigid rolling wheelset (y toward the right rail; SI)."""

    @overload
    def __init__(self, track: Track, centred: Optional[CentredContact] = None) -> None: ...
    @overload
    def __init__(self, geometry: ContactGeometry) -> None: ...
    @property
    def solver(self) -> ContactSolver: ...
    def table(
        self, y_max: float = 0.010, step: float = 1e-5, yaw: float = 0.0, yaw_per_metre: float = 0.0
    ) -> dict[str, Any]:
        """Dict of arrays lateral, yaw, roll, vertical, rolling_radius (n, 2), delta_r,
        contact_angle, wheel_s, rail_y, rail_z, track_x/y/z, lead, competing_gap, competing_s,
        flange, residual; jumps (list of dicts); stopped (str)."""
    def at_poses(self, lateral: ArrayLike, yaw: ArrayLike = 0.0, step: float = 1e-4) -> dict[str, Any]:
        """The contact at each pose, continued from the centre; the keys of table(), jumps per pose.
        Raises ComputationError."""

# --- EN 15302 ---------------------------------------------------------------------------------

def delta_r(
    left: Track,
    right: Optional[Track] = None,
    y_max: float = 0.010,
    step: float = 1e-4,
    scan_step: float = 2e-5,
) -> dict[str, Any]:
    """EN 15302 delta r (independent wheels): y, r_left, r_right, delta_r [m]; per side (n, 2):
    wheel_s, rail_y, rail_z, track_lateral [m], contact_angle [rad], flange, competing_gap,
    competing_wheel_s; jumps."""

def equivalent_conicity(y: ArrayLike, delta_r: ArrayLike, amplitudes: ArrayLike) -> dict[str, Any]:
    """Equivalent conicity of a delta r table (y, delta r [m]) at amplitudes [m]: amplitude,
    nonlinear, regression, harmonic, y_minus, y_plus, wavelength_factor, extrapolated."""

# --- motion -----------------------------------------------------------------------------------

@overload
def linear_kinematics(r: float, d: float, h: float, c2w: float, c2r: float) -> dict[str, Any]: ...
@overload
def linear_kinematics(geometry: ContactGeometry) -> dict[str, Any]: ...

class TaylorCoefficients:
    """Eq. (6) per unit spin rate; tables [i, j] of psi^i theta^j (rad)."""

    order: int
    @property
    def yaw(self) -> FloatArray: ...
    @property
    def roll(self) -> FloatArray: ...
    @property
    def forward(self) -> FloatArray: ...
    @property
    def lateral(self) -> FloatArray: ...
    def a(self, i: int, j: int) -> float: ...
    def b(self, i: int, j: int) -> float: ...
    def c(self, i: int, j: int) -> float: ...
    def y(self, i: int, j: int) -> float: ...
    @property
    def a01(self) -> float: ...
    @property
    def a03(self) -> float: ...
    @property
    def a21(self) -> float: ...
    @property
    def b10(self) -> float: ...
    @property
    def b30(self) -> float: ...
    @property
    def b12(self) -> float: ...
    @property
    def c00(self) -> float: ...
    @property
    def c20(self) -> float: ...
    @property
    def c02(self) -> float: ...
    @property
    def frequency_ratio(self) -> float: ...
    @property
    def kappa(self) -> float: ...
    @property
    def beta_roll(self) -> float: ...
    def frequency_ratio_at(self, yaw_amplitude: float) -> float: ...
    def symmetry_zero_size(self, up_to: int = 3) -> float: ...

def taylor_coefficients(geometry: ContactGeometry, order: int = 3) -> TaylorCoefficients: ...
def validity_radius(geometry: ContactGeometry, taylor: TaylorCoefficients) -> dict[str, Any]: ...
def orbit(
    geometry: ContactGeometry,
    amplitude: float,
    kind: Literal["lateral", "yaw"] = "lateral",
    periods: int = 1,
    rtol: float = 1e-10,
    trajectory: bool = True,
    coordinate: Literal["lateral", "roll"] = "lateral",
    max_time: float = 1e5,
    half_period: bool = False,
) -> dict[str, Any]:
    """One orbit (CVODE) through the jumps; amplitude [m] (lateral) or [rad] (yaw); with
    half_period, half the integration by reversibility where it holds."""

def backbone(
    geometry: ContactGeometry,
    amplitudes: Sequence[float],
    kind: Literal["lateral", "yaw"] = "lateral",
    rtol: float = 1e-10,
    coordinate: Literal["lateral", "roll"] = "lateral",
) -> dict[str, Any]:
    """One orbit per amplitude: a dict of arrays."""

def analyse(
    wheel: Optional[str] = None,
    rail: Optional[str] = None,
    *,
    local: Optional[str] = None,
    gauge: float = 1.435,
    inclination: float = 40.0,
    flange_back: float = 1.360,
    radius: float = 0.460,
    wheel_right: Optional[str] = None,
    rail_right: Optional[str] = None,
    radius_right: Optional[float] = None,
    smoothing: Optional[float] = None,
    smoothing_check: Optional[float] = None,
    uncertainty: Optional[int] = None,
    amplitudes: Optional[Sequence[float]] = None,
    yaw_amplitudes: Sequence[float] = ...,
    yaw: float = 0.0,
    yaw_per_metre: float = 0.0,
    poses: Optional[str] = None,
    pose_gap: float = 5e-4,
    rtol: float = 1e-10,
) -> dict[str, Any]:
    """The CLI's JSON document for the same input (arguments in SI; inclination N of 1:N)."""

def batch_pairs(
    manifest: Optional[str] = None,
    *,
    wheels: Optional[str] = None,
    rails: Optional[str] = None,
    pairing: str = "cross",
    gauge: float = 1.435,
    inclination: float = 40.0,
    flange_back: float = 1.360,
    radius: float = 0.460,
) -> list[dict[str, Any]]:
    """The pairs of a batch manifest (or of two file patterns) as dicts, in the manifest's units."""

def batch_settings(
    *, analyses: str = "all", smoothing: Optional[float] = None, rtol: float = 1e-10
) -> str:
    """The batch settings checked, as the CLI's batch records them."""

def batch_row(
    pair: dict[str, Any],
    *,
    analyses: str = "all",
    smoothing: Optional[float] = None,
    rtol: float = 1e-10,
) -> dict[str, Any]:
    """One pair's row of the CLI's summary.jsonl (a bad file is an error row). Releases the GIL."""
