"""Type stubs of the `cdpr` package (Python bindings of the Rust toolkit).

Units are SI throughout: m, N, kg, s, rad. Poses are ``[x, y, z, rx, ry, rz]`` with
``R = Rz(rz) · Ry(ry) · Rx(rx)``. ``m`` is the robot's number of cables, ``N`` the number of
rows of a batch. Every array-like argument accepts NumPy arrays, lists and tuples (cast to
float64). Bad options raise :class:`Error` with the reason the ``cdpr`` command line gives for
the same mistake, the option named as the keyword argument (``tension_ref=`` for
``--tension-ref``); per-row problems are statuses in the result, never exceptions.
"""

from __future__ import annotations

from typing import Any, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__version__: str

_ArrayLike = npt.ArrayLike
_FloatArray = npt.NDArray[np.float64]
_StrArray = npt.NDArray[np.str_]
_BoolArray = npt.NDArray[np.bool_]
_Range = Tuple[float, float, int]

class Error(ValueError):
    """Bad input: unknown option, wrong shape, invalid robot or model file."""

def robots() -> list[str]:
    """Names of the built-in robots (``cdpr robots``): tho8, large16, planar4, camera4."""

@final
class Robot:
    """A validated robot model (SPEC §2)."""

    @staticmethod
    def load(name_or_path: str) -> Robot:
        """A built-in robot name or a path to a robot ``.toml`` file."""
    @staticmethod
    def from_toml(text: str, file: str = "<string>") -> Robot:
        """Parses TOML text; ``file`` names it in error messages."""
    def to_toml(self) -> str:
        """The model as TOML (``cdpr show``); loads back to the same robot."""
    @property
    def name(self) -> str: ...
    @property
    def motion(self) -> str:
        """``3R3T``, ``2R3T``, ``3T``, ``1R2T`` or ``2T``."""
    @property
    def cable_count(self) -> int:
        """Number of cables ``m``."""
    @property
    def dof(self) -> int:
        """Degrees of freedom ``n``."""
    @property
    def mass_kg(self) -> float:
        """Platform mass, kg."""
    @property
    def anchors_m(self) -> _FloatArray:
        """``(m, 3)`` anchors ``a_i`` in the base frame, m."""
    @property
    def attachments_m(self) -> _FloatArray:
        """``(m, 3)`` attachments ``b_i`` in the platform frame, m."""
    @property
    def diameters_m(self) -> _FloatArray:
        """``(m,)`` cable diameters, m."""
    @property
    def tension_min_n(self) -> _FloatArray:
        """``(m,)`` lower tension bounds, N."""
    @property
    def tension_max_n(self) -> _FloatArray:
        """``(m,)`` upper tension bounds, N."""
    def ik(
        self,
        poses: _ArrayLike,
        tension: str = "qpa",
        tension_ref: Union[str, _ArrayLike, None] = None,
        cable: str = "straight",
        coupling: str = "decoupled",
        payload_kg: float = 0.0,
        wrench: Optional[_ArrayLike] = None,
    ) -> IkSolution:
        """Inverse kinematics with tensions and sag (``cdpr ik``), same defaults as the CLI.

        poses: ``(N, 6)`` or ``(6,)`` (treated as ``N = 1``), m and rad.
        tension: ``dsa`` | ``qpa`` | ``cf`` (alias ``fcdf``) | ``icf``.
        tension_ref: ``"min"`` (default) | ``"mid"`` | ``m`` tensions (N), qpa's reference.
        cable: ``straight`` | ``elastic`` | ``catenary`` | ``elastic-catenary`` |
        ``icspa:FILE`` | ``cspa:FILE`` (an ANFIS sag surrogate instead of the per-cable solve:
        decoupled only; ``max_deflection_m``/``tension_anchor_n`` NaN, ``elongation_m`` 0).
        coupling: ``decoupled`` (thesis) | ``coupled`` (catenary end forces in the equilibrium).
        payload_kg: point mass at the platform origin, kg (≥ 0).
        wrench: extra ``(6,)`` wrench at the platform origin in the base frame, N and N·m.
        """
    def fk(
        self,
        lengths: _ArrayLike,
        cable: str = "straight",
        guess: Optional[_ArrayLike] = None,
        payload_kg: float = 0.0,
        wrench: Optional[_ArrayLike] = None,
        spread_starts: int = 0,
    ) -> FkSolution:
        """Forward kinematics (``cdpr fk``) for ``(m,)`` unstrained lengths (m), or for every
        row of ``(N, m)`` lengths (in parallel, without the GIL; the results gain a leading
        ``N`` axis and a row that cannot be solved has status ``"error"``).

        A sagging ``cable`` model lets the platform settle under the cables' end forces and
        the load. ``guess``: initial pose ``(6,)`` (default: a closed-form estimate from the
        lengths, SPEC §7.2), or ``(N, 6)`` one per row. ``spread_starts`` (no guess, elastic
        and sagging cables): this many more starts over the anchors' box and
        tilts up to ±0.6 rad, for rest poses the default search does not look for
        (``cdpr fk --spread-starts``; at most 10,000); one more makes the status
        ``"ambiguous"``.
        """
    def cspa_dataset(
        self,
        samples: int = 8000,
        seed: int = 1,
        box: Optional[Sequence[Tuple[float, float]]] = None,
        tension: str = "qpa",
        tension_ref: Union[str, _ArrayLike, None] = None,
        shard: Optional[Tuple[int, int]] = None,
    ) -> dict[str, Any]:
        """The CSPA data set (``cdpr dataset cspa``): ``pose`` ``(K, 6)``,
        ``sag_correction_m`` ``(K, m)``, ``dropped``, ``draws``. ``box``: six ``(lo, hi)``
        ranges (m, rad). ``shard=(i, n)``: only shard ``i`` of ``n`` of the draws."""
    def __reduce__(self) -> Tuple[Any, Tuple[str, str]]:
        """Pickles as its TOML (for Dask workers and multiprocessing)."""
    def sag(
        self,
        horizontal_m: _ArrayLike,
        vertical_m: _ArrayLike,
        tension_n: _ArrayLike,
        cable_index: int = 0,
        model: str = "catenary",
    ) -> SagResult:
        """``cdpr sag --robot R --cable-index i``: broadcast arrays of horizontal offset (m),
        height of the platform end above the anchor (m) and platform-end tension (N)."""
    def stiffness(
        self,
        poses: _ArrayLike,
        tension: str = "qpa",
        tension_ref: Union[str, _ArrayLike, None] = None,
        cable: str = "elastic-catenary",
        coupling: str = "coupled",
        payload_kg: float = 0.0,
        wrench: Optional[_ArrayLike] = None,
    ) -> StiffnessResult:
        """``cdpr stiffness`` at ``(N, 6)`` or ``(6,)`` poses: the same as
        :func:`stiffness` ``(self, poses, …)``."""
    def workspace(
        self,
        criterion: str = "wfw",
        grid: Optional[Sequence[_Range]] = None,
        orientation: Optional[_ArrayLike] = None,
        position: Optional[_ArrayLike] = None,
        orientation_grid: Optional[Sequence[_Range]] = None,
        cable: str = "straight",
        tension: Optional[str] = None,
        method: str = "hyperplane",
        margin: Optional[str] = None,
        payload_kg: float = 0.0,
        wrench: Optional[_ArrayLike] = None,
        wrench_box: Optional[_ArrayLike] = None,
        shard: Optional[Tuple[int, int]] = None,
        min_stiffness_n_per_m: Optional[float] = None,
    ) -> WorkspaceResult:
        """Workspace grid (``cdpr workspace``).

        criterion: ``wcw`` | ``wfw`` | ``stiffness`` (with ``min_stiffness_n_per_m``, N/m, and
        ``cable`` elastic, catenary or elastic-catenary: smallest translational stiffness ≥ it).
        grid: ``((x0, x1, nx), (y0, y1, ny), (z0, z1, nz))``, m, endpoints included, at a fixed
        ``orientation`` ``(rx, ry, rz)`` (rad, default 0); or ``orientation_grid`` of three
        rad ranges at a fixed ``position`` ``(x, y, z)``.
        cable: ``straight`` | ``catenary`` | ``elastic-catenary`` (WFW with the coupled sag
        IK; ``tension``: ``dsa`` | ``qpa``, default qpa; the margin is the tension slack, N).
        method: ``hyperplane`` | ``lp``. margin: ``capacity`` | ``tension-distance`` (WFW).
        wrench_box: ``(6,)`` half-widths of a box of extra wrenches, N and N·m (≥ 0).
        shard: ``(i, n)``, only shard ``i`` of ``n`` of the grid's points (``1 ≤ i ≤ n``,
        ``cdpr workspace --shard i/n``); ``feasible``/``margin`` are then ``(P,)``.
        """

@final
class IkSolution:
    """``N`` poses' inverse kinematics; ``(N, m)`` arrays are NaN where ``status != "ok"``."""

    status: _StrArray
    """``(N,)`` ``"ok"`` | ``"infeasible"`` | ``"error"``."""
    message: list[Optional[str]]
    """Why the status is not ok (None where ok)."""
    pose: _FloatArray
    """``(N, 6)`` the poses as given."""
    chord_m: _FloatArray
    """``(N, m)`` straight distance anchor → platform point, m."""
    length_m: _FloatArray
    """``(N, m)`` unstrained length the winch pays out (joint command), m."""
    arc_length_m: _FloatArray
    """``(N, m)`` strained arc length, m."""
    sag_correction_m: _FloatArray
    """``(N, m)`` ``arc_length − chord`` (≥ 0), m."""
    elongation_m: _FloatArray
    """``(N, m)`` ``arc_length − length`` (elastic stretch), m."""
    max_deflection_m: _FloatArray
    """``(N, m)`` largest distance cable curve ↔ chord, m."""
    tension_n: _FloatArray
    """``(N, m)`` tension at the platform end, N."""
    tension_anchor_n: _FloatArray
    """``(N, m)`` tension at the anchor end, N."""
    equilibrium_residual: _FloatArray
    """``(N,)`` ``‖A τ + w‖`` with the model's end forces, N."""
    iterations: npt.NDArray[np.uint64]
    """``(N,)`` tension-solver iterations."""
    in_domain: Optional[_BoolArray]
    """``(N,)`` with a surrogate: every cable's input in its training domain; else None."""
    tension_method: str
    cable_model: str
    coupling: str
    @property
    def ok(self) -> _BoolArray:
        """``(N,)`` ``status == "ok"``."""
    def __len__(self) -> int: ...

@final
class FkSolution:
    """Forward-kinematics result: for ``(N, m)`` lengths every field has a leading ``N``."""

    pose: _FloatArray
    """``(6,)`` or ``(N, 6)`` pose, m and rad (NaN in error rows)."""
    status: Union[str, _StrArray]
    """``converged`` | ``max_iterations`` | ``singular`` (``error``: a batch row not solved)."""
    message: Optional[list[Optional[str]]]
    """Batch only: why a row's status is ``error``."""
    residual: Union[float, _FloatArray]
    iterations: Union[int, npt.NDArray[np.uint64]]
    cable_model: str
    H_n: _FloatArray
    """``(m,)`` or ``(N, m)`` horizontal tension at the platform end, N (no columns for
    straight cables)."""
    V_n: _FloatArray
    """Vertical tension at the platform end, N."""
    tension_n: _FloatArray
    chord_m: _FloatArray
    sag_correction_m: _FloatArray

@final
class SagResult:
    """``cdpr.sag`` arrays of the broadcast input shape, by attribute or key.

    Values are NaN where ``status != "ok"``.
    """

    status: _StrArray
    """``"ok"``, a cable-solver status (``slack``, ``infeasible``, …) or ``"error"``."""
    H_n: _FloatArray
    """Horizontal tension component at the platform end, N."""
    V_n: _FloatArray
    """Vertical tension component at the platform end, N."""
    chord_m: _FloatArray
    length_m: _FloatArray
    """Unstrained length, m."""
    arc_length_m: _FloatArray
    sag_correction_m: _FloatArray
    """``arc_length − chord``, m."""
    elongation_m: _FloatArray
    max_deflection_m: _FloatArray
    tension_n: _FloatArray
    tension_anchor_n: _FloatArray
    horizontal_m: _FloatArray
    vertical_m: _FloatArray
    iterations: _FloatArray
    model: str
    message: list[Optional[str]]
    """Per element (C order): why the status is not ok."""
    def __getitem__(self, key: str, /) -> Any: ...
    def __contains__(self, key: str, /) -> bool: ...
    def keys(self) -> list[str]: ...
    def to_dict(self) -> dict[str, Any]: ...

def sag(
    horizontal_m: _ArrayLike,
    vertical_m: _ArrayLike,
    tension_n: _ArrayLike,
    diameter_m: Optional[_ArrayLike] = None,
    material: str = "steel",
    model: str = "catenary",
    linear_density_kg_per_m: Optional[float] = None,
    youngs_modulus_pa: Optional[float] = None,
    axial_stiffness_n: Optional[float] = None,
    gravity_m_s2: float = 9.81,
) -> SagResult:
    """One sagging cable (``cdpr sag``), vectorised over broadcast arrays.

    horizontal_m: horizontal distance anchor → platform end (≥ 0), m.
    vertical_m: height of the platform end above the anchor (negative: below), m.
    tension_n: tension at the platform end, N.
    diameter_m: cable diameter, m (None: 0.005); with ``material`` (steel | dyneema) it gives
    the density and modulus of SPEC §2.
    model: ``straight`` | ``elastic`` | ``catenary`` | ``elastic-catenary``.
    """

def icspa_dataset(
    samples: int = 20_000, seed: int = 1, shard: Optional[Tuple[int, int]] = None
) -> dict[str, Any]:
    """The ICSPA data set (``cdpr dataset icspa``): ``(K,)`` arrays ``chord_m``,
    ``vertical_m``, ``horizontal_m``, ``tension_n``, ``diameter_m``, ``sag_correction_m``,
    and ``dropped``, ``draws``. ``shard=(i, n)``: only shard ``i`` of ``n`` of the draws."""

def shard_range(rows: int, i: int, n: int) -> Tuple[int, int]:
    """Rows ``(start, stop)`` of shard ``i`` of ``n`` (``1 ≤ i ≤ n``) among ``rows``."""

@final
class Surrogate:
    """A sag surrogate file (``cdpr train``, ``models/*.json``: ICSPA, icspa-scaled, CSPA) or a
    plain single-output ANFIS JSON file of the ``anfis`` crate."""

    @staticmethod
    def load(path: str) -> Surrogate: ...
    def predict(self, x: _ArrayLike) -> _FloatArray:
        """Sag correction ΔL, m. ICSPA: ``(N, 4)`` columns chord_m, vertical_m, tension_n,
        diameter_m → ``(N,)``; CSPA: ``(N, 6)`` poses → ``(N, m)``; plain ANFIS:
        ``(N, n_inputs)`` → ``(N,)``. NaN for non-finite rows; never clamped."""
    def in_domain(self, x: _ArrayLike) -> _BoolArray:
        """``(N,)`` the row lies in the training domain (else the prediction extrapolates)."""
    @property
    def kind(self) -> str:
        """``icspa`` | ``icspa-scaled`` | ``cspa`` | ``anfis``."""
    @property
    def n_inputs(self) -> int: ...
    @property
    def n_outputs(self) -> int:
        """1, or the cable count of a CSPA model."""
    @property
    def input_names(self) -> list[str]: ...
    @property
    def input_ranges(self) -> Optional[_FloatArray]:
        """Plain ANFIS: ``(n_inputs, 2)`` training ``[min, max]``; None otherwise."""
    @property
    def robot(self) -> Optional[str]:
        """The robot a CSPA model was trained for."""

@final
class WorkspaceResult:
    """A workspace grid; ``feasible``/``margin`` have the grid's 3-D shape."""

    feasible: _BoolArray
    margin: _FloatArray
    """Capacity margin or tension distance (N; WCW: normalised), negative outside."""
    points: _FloatArray
    """``(P, 6)`` grid poses in C order of ``feasible``."""
    shard: Optional[Tuple[int, int]]
    """``(i, n)`` for a shard of the grid, else None."""
    first_point: int
    """Grid index of ``points[0]``."""
    grid_points: int
    """Points of the whole grid."""
    axes: list[_FloatArray]
    """The three axis value arrays."""
    criterion: str
    method: str
    margin_name: str
    margin_unit: str
    points_count: int
    feasible_count: int
    fraction: float
    box_measure: float
    """Box measure over the varying axes (m³ for an x, y, z grid)."""
    feasible_measure: float
    """``fraction × box_measure``."""

def stiffness(
    robot: Robot,
    poses: _ArrayLike,
    tension: str = "qpa",
    tension_ref: Union[str, _ArrayLike, None] = None,
    cable: str = "elastic-catenary",
    coupling: str = "coupled",
    payload_kg: float = 0.0,
    wrench: Optional[_ArrayLike] = None,
) -> StiffnessResult:
    """Stiffness, natural frequencies and compliance at ``(N, 6)`` or ``(6,)`` poses
    (``cdpr stiffness``, SPEC §7.5). The unstrained lengths held fixed are those the inverse
    kinematics computes with ``tension``, ``cable``, ``coupling`` and ``payload_kg``;
    ``wrench`` is the small extra wrench whose displacement ``K⁻¹ δw`` is returned (not part
    of that load). ``cable="straight"`` raises :class:`Error` (rigid cables)."""

@final
class StiffnessResult:
    """Per-pose stiffness; ``n`` is the motion pattern's dimension."""

    status: _StrArray
    """``(N,)`` ``ok``, ``infeasible``, ``unstable``, ``rigid`` or ``error``."""
    message: list[Optional[str]]
    pose: _FloatArray
    stiffness_matrix: _FloatArray
    """``(N, n, n)`` ``K`` in pattern order: N/m, N/rad, N, N·m/rad (NaN unless ok)."""
    length_m: _FloatArray
    """``(N, m)`` unstrained lengths held fixed, m."""
    natural_frequencies_hz: _FloatArray
    """``(N, n)`` ascending, Hz (negative: unstable direction)."""
    min_translational_stiffness_n_per_m: _FloatArray
    asymmetry: _FloatArray
    equilibrium_residual: _FloatArray
    compliance_displacement: Optional[_FloatArray]
    """``(N, n)`` ``K⁻¹ δw`` (m, rad); None without ``wrench``."""
    tension_method: str
    cable_model: str
    coupling: str
    def __len__(self) -> int: ...
