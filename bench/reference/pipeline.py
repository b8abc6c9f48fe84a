#!/usr/bin/env python3
"""SciPy reference pipeline for the ``cdpr`` side-by-side benchmark.

This module re-implements, with numpy and scipy only, the kernels of the ``cdpr`` Rust
toolkit that the benchmark compares (SPEC §1, §3.1–3.4, §3.6):

* :func:`straight_ik` – straight-cable inverse kinematics and structure matrix
  (``l_i = a_i − r − R b_i``, ``R = Rz(rz)·Ry(ry)·Rx(rx)``, column i of ``A`` =
  ``[u_i; (R b_i) × u_i]``);
* :func:`gravity_wrench` – the platform weight as a wrench at the platform origin;
* :func:`dsa` – tension distribution ``min Σ τ`` s.t. ``A τ = −w``, ``τ_min ≤ τ ≤ τ_max``
  with ``scipy.optimize.linprog(method="highs-ds")`` (HiGHS dual simplex);
* :func:`qpa` – ``min ½‖τ − τ_ref‖²`` under the same constraints with
  ``scipy.optimize.minimize(method="SLSQP")`` and tight tolerances (the way a user would
  write it); :func:`qpa_trust_constr` is a second, independent solver used by the tests;
* :func:`solve_catenary` – TRDA: thesis eq. 4.38 solved with ``scipy.optimize.fsolve``
  (MINPACK ``hybrj``, Powell's dogleg) with the analytic Jacobian;
* :func:`sag_ik` – decoupled sag inverse kinematics for one pose (straight IK → tension
  distribution → one catenary solve per cable → ``length_m`` = arc length);
* :class:`AnfisModel` – evaluates a first-order Takagi–Sugeno ANFIS JSON (the Rust ``anfis``
  crate's layout, or a hand-written one);
* :class:`IcspaModel` – the per-cable ICSPA sag prediction of a ``cdpr`` model file
  (``models/icspa.json``): ``λ = w·L/τ``, ``s = z/L`` → ANFIS → ``ΔL``, as
  ``cdpr ik --cable icspa:FILE`` computes it; timed only when a model file is given.

Command line (see ``README.md``)::

    python pipeline.py kernels --poses P.csv --robot tho8 --out results.json [--model M.json]
    python pipeline.py batch   --poses P.csv --robot tho8 --out results.jsonl [--tension dsa]
    python pipeline.py icspa-check --robot tho8 --model models/icspa.json --rust R.jsonl

Units are SI throughout (m, N, kg, s, rad).
"""

from __future__ import annotations

import os

# One core, like the Rust targets (SPEC §6): the matrices are 6 × 8, so BLAS threads only
# add overhead. Must be set before numpy is imported; an explicit user setting wins.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import csv  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import platform  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from dataclasses import dataclass, field  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Callable, Optional, Sequence  # noqa: E402

import numpy as np  # noqa: E402
import scipy  # noqa: E402
from scipy.optimize import Bounds, LinearConstraint, fsolve, linprog, minimize  # noqa: E402

# ----------------------------------------------------------------------------------------
# Robot models (SPEC §2)
# ----------------------------------------------------------------------------------------

#: Steel wire rope and Dyneema (SPEC §2): linear density = factor · d² (kg/m), modulus (Pa).
MATERIALS = {
    "steel": {"density_factor": 4000.0, "youngs_modulus_pa": 100e9},
    "dyneema": {"density_factor": 640.0, "youngs_modulus_pa": 30e9},
}

#: Rows of the 6-row wrench kept by each motion pattern (SPEC §1).
MOTION_ROWS = {
    "3R3T": (0, 1, 2, 3, 4, 5),
    "2R3T": (0, 1, 2, 3, 4),
    "3T": (0, 1, 2),
    "1R2T": (0, 2, 4),
    "2T": (0, 2),
}

STANDARD_GRAVITY = 9.81


def _cables(anchors, attachments):
    return [{"anchor_m": list(a), "attachment_m": list(b)} for a, b in zip(anchors, attachments)]


#: The built-in robots of SPEC §2, written in the layout of the TOML model file.
BUILTIN_ROBOTS = {
    "tho8": {
        "name": "tho8",
        "motion": "3R3T",
        "platform": {"mass_kg": 80.0, "com_m": [0.0, 0.0, 0.0]},
        "cable": {"diameter_m": 0.005, "material": "steel",
                  "tension_min_n": 50.0, "tension_max_n": 1000.0},
        "cables": _cables(
            [(-2.5, -2.25, 4), (-2.25, -2.5, 4), (2.25, -2.5, 4), (2.5, -2.25, 4),
             (2.5, 2.25, 4), (2.25, 2.5, 4), (-2.25, 2.5, 4), (-2.5, 2.25, 4)],
            [(-0.3, 0.3, 0.2), (0.3, -0.3, -0.2), (-0.3, -0.3, 0.2), (0.3, 0.3, -0.2),
             (0.3, -0.3, 0.2), (-0.3, 0.3, -0.2), (0.3, 0.3, 0.2), (-0.3, -0.3, -0.2)],
        ),
    },
    "large16": {
        "name": "large16",
        "motion": "3R3T",
        "platform": {"mass_kg": 80.0, "com_m": [0.0, 0.0, 0.0]},
        "cable": {"diameter_m": 0.006, "material": "steel",
                  "tension_min_n": 50.0, "tension_max_n": 2000.0},
        "cables": _cables(
            [(-8, -7.5, 8), (-7.5, -8, 8), (7.5, -8, 8), (8, -7.5, 8),
             (8, 7.5, 8), (7.5, 8, 8), (-7.5, 8, 8), (-8, 7.5, 8)],
            [(-0.5, 0.5, 0.5), (0.5, -0.5, -0.5), (-0.5, -0.5, 0.5), (0.5, 0.5, -0.5),
             (0.5, -0.5, 0.5), (-0.5, 0.5, -0.5), (0.5, 0.5, 0.5), (-0.5, -0.5, -0.5)],
        ),
    },
    "planar4": {
        "name": "planar4",
        "motion": "1R2T",
        "platform": {"mass_kg": 5.0, "com_m": [0.0, 0.0, 0.0]},
        "cable": {"diameter_m": 0.0015, "material": "steel",
                  "tension_min_n": 10.0, "tension_max_n": 500.0},
        "cables": _cables(
            [(-1, 0, 2), (1, 0, 2), (1, 0, 0), (-1, 0, 0)],
            [(0.1, 0, 0.1), (-0.1, 0, 0.1), (-0.1, 0, -0.1), (0.1, 0, -0.1)],
        ),
    },
    "camera4": {
        "name": "camera4",
        "motion": "3T",
        "platform": {"mass_kg": 5.0, "com_m": [0.0, 0.0, 0.0]},
        "cable": {"diameter_m": 0.002, "material": "steel",
                  "tension_min_n": 1.0, "tension_max_n": 500.0},
        "cables": _cables([(-5, -5, 5), (5, -5, 5), (5, 5, 5), (-5, 5, 5)], [(0, 0, 0)] * 4),
    },
}


@dataclass(frozen=True)
class Robot:
    """A cable robot, reduced to what the benchmarked kernels need.

    Arrays have one row per cable (``m`` cables).
    """

    name: str
    motion: str
    anchors: np.ndarray  #: (m, 3) anchors a_i in B, m
    attachments: np.ndarray  #: (m, 3) attachments b_i in E, m
    mass_kg: float
    com_m: np.ndarray  #: (3,) centre of mass in E, m
    gravity: np.ndarray  #: (3,) gravity vector in B, m/s²
    diameter_m: np.ndarray  #: (m,) cable diameters, m
    weight_n_per_m: np.ndarray  #: (m,) w = ρ_L·g, cable weight per metre, N/m
    tension_min_n: np.ndarray  #: (m,)
    tension_max_n: np.ndarray  #: (m,)

    @property
    def cable_count(self) -> int:
        return len(self.anchors)

    @property
    def rows(self) -> tuple:
        """Rows of the wrench / structure matrix kept by the motion pattern."""
        return MOTION_ROWS[self.motion]


def robot_from_spec(spec: dict) -> Robot:
    """Builds a :class:`Robot` from a dict laid out like the TOML model file (SPEC §2).

    Only the keys the benchmark needs are read; per-cable entries may override any key of
    the ``[cable]`` table.
    """
    motion = spec.get("motion", "3R3T")
    if motion not in MOTION_ROWS:
        raise ValueError(f"motion: unknown motion pattern {motion!r}")
    gvec = np.asarray(spec.get("gravity_m_s2", [0.0, 0.0, -STANDARD_GRAVITY]), dtype=float)
    g = float(np.linalg.norm(gvec))
    defaults = spec.get("cable", {})
    anchors, attachments, diam, weight, tmin, tmax = [], [], [], [], [], []
    for i, entry in enumerate(spec["cables"]):
        c = {**defaults, **entry}
        d = float(c.get("diameter_m", float("nan")))
        if "linear_density_kg_per_m" in c:
            rho = float(c["linear_density_kg_per_m"])
        elif "material" in c:
            rho = MATERIALS[c["material"]]["density_factor"] * d * d
        else:
            raise ValueError(f"cables[{i}]: needs `material` or `linear_density_kg_per_m`")
        anchors.append(c["anchor_m"])
        attachments.append(c["attachment_m"])
        diam.append(d)
        weight.append(rho * g)
        tmin.append(float(c["tension_min_n"]))
        tmax.append(float(c["tension_max_n"]))
    plat = spec["platform"]
    return Robot(
        name=spec.get("name", "robot"),
        motion=motion,
        anchors=np.asarray(anchors, dtype=float),
        attachments=np.asarray(attachments, dtype=float),
        mass_kg=float(plat["mass_kg"]),
        com_m=np.asarray(plat.get("com_m", [0.0, 0.0, 0.0]), dtype=float),
        gravity=gvec,
        diameter_m=np.asarray(diam),
        weight_n_per_m=np.asarray(weight),
        tension_min_n=np.asarray(tmin),
        tension_max_n=np.asarray(tmax),
    )


def load_robot(name_or_path: str) -> Robot:
    """A built-in robot by name (``tho8``, ``large16``, ``planar4``, ``camera4``) or a
    robot ``.toml`` file."""
    if name_or_path in BUILTIN_ROBOTS:
        return robot_from_spec(BUILTIN_ROBOTS[name_or_path])
    import tomllib  # Python ≥ 3.11

    with open(name_or_path, "rb") as f:
        return robot_from_spec(tomllib.load(f))


# ----------------------------------------------------------------------------------------
# Straight kinematics and statics (SPEC §1, §3.1)
# ----------------------------------------------------------------------------------------


def rotation(rx: float, ry: float, rz: float) -> np.ndarray:
    """``R = Rz(rz) · Ry(ry) · Rx(rx)`` (roll-pitch-yaw about fixed axes)."""
    cx, sx = math.cos(rx), math.sin(rx)
    cy, sy = math.cos(ry), math.sin(ry)
    cz, sz = math.cos(rz), math.sin(rz)
    return np.array([
        [cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx],
        [sz * cy, sz * sy * sx + cz * cx, sz * sy * cx - cz * sx],
        [-sy, cy * sx, cy * cx],
    ])


@dataclass
class StraightIk:
    """Result of the straight-cable inverse kinematics for one pose."""

    rotation: np.ndarray  #: (3, 3) R
    platform_points: np.ndarray  #: (m, 3) M_i = r + R b_i in B
    rb: np.ndarray  #: (m, 3) R b_i
    l: np.ndarray  #: (m, 3) l_i = a_i − r − R b_i
    chord_m: np.ndarray  #: (m,) |l_i|
    u: np.ndarray  #: (m, 3) unit vectors platform → anchor
    structure: np.ndarray  #: (rows, m) structure matrix A (rows of the motion pattern)


def straight_ik(robot: Robot, pose: Sequence[float]) -> StraightIk:
    """Straight-cable inverse kinematics and structure matrix (SPEC §1, thesis 3.1–3.2)."""
    r = np.asarray(pose[:3], dtype=float)
    R = rotation(pose[3], pose[4], pose[5])
    rb = robot.attachments @ R.T
    points = r + rb
    l = robot.anchors - points
    chord = np.sqrt(np.einsum("ij,ij->i", l, l))
    u = l / chord[:, None]
    A = np.vstack((u.T, np.cross(rb, u).T))
    if robot.motion != "3R3T":
        A = A[list(robot.rows)]
    return StraightIk(R, points, rb, l, chord, u, A)


def gravity_wrench(robot: Robot, R: np.ndarray) -> np.ndarray:
    """Wrench of the platform weight at the platform origin, in B: ``[m g; (R c) × m g]``,
    reduced to the rows of the motion pattern."""
    f = robot.mass_kg * robot.gravity
    w = np.concatenate((f, np.cross(R @ robot.com_m, f)))
    return w if robot.motion == "3R3T" else w[list(robot.rows)]


# ----------------------------------------------------------------------------------------
# Tension distribution (SPEC §3.2)
# ----------------------------------------------------------------------------------------

#: Largest equilibrium residual ‖Aτ + w‖ (N) accepted as a feasible solution.
FEASIBILITY_TOL_N = 1e-6


@dataclass
class TensionResult:
    """A tension distribution: ``status`` is ``feasible`` or ``infeasible``."""

    status: str
    tensions_n: Optional[np.ndarray]
    objective: float
    residual_n: float  #: ‖A τ + w‖ (nan when no τ)
    solver_status: int  #: the SciPy solver's own status code
    message: str = ""


def _residual(A, w, tau) -> float:
    return float(np.linalg.norm(A @ tau + w))


def dsa(A: np.ndarray, w: np.ndarray, tmin: np.ndarray, tmax: np.ndarray) -> TensionResult:
    """DSA: ``min Σ τ_i`` s.t. ``A τ = −w``, ``τ_min ≤ τ ≤ τ_max``, solved with HiGHS's
    dual simplex (``scipy.optimize.linprog(method="highs-ds")``)."""
    res = linprog(np.ones(A.shape[1]), A_eq=A, b_eq=-w, bounds=np.column_stack((tmin, tmax)),
                  method="highs-ds")
    if res.status != 0 or res.x is None:
        return TensionResult("infeasible", None, math.nan, math.nan, res.status, res.message)
    tau = res.x
    resid = _residual(A, w, tau)
    status = "feasible" if resid <= FEASIBILITY_TOL_N else "infeasible"
    return TensionResult(status, tau, float(res.fun), resid, res.status, res.message)


def _reference(tmin, tmax, tref):
    if tref is None or (isinstance(tref, str) and tref == "min"):
        return np.asarray(tmin, dtype=float)
    if isinstance(tref, str) and tref == "mid":
        return 0.5 * (np.asarray(tmin) + np.asarray(tmax))
    return np.asarray(tref, dtype=float)


def _qpa_start(A, w, tmin, tmax, ref):
    """Projection of ``ref`` onto ``A τ = −w``, clipped to the bounds: a start point."""
    x0 = ref - np.linalg.pinv(A) @ (A @ ref + w)
    return np.clip(x0, tmin, tmax)


def _qpa_result(A, w, tmin, tmax, ref, tau, success, code, message) -> TensionResult:
    """Feasible when the solver succeeded, τ is within 1e-9 N of its bounds (then clipped
    onto them) and the equilibrium residual is ≤ :data:`FEASIBILITY_TOL_N`."""
    inside = bool(np.all(tau >= tmin - 1e-9) and np.all(tau <= tmax + 1e-9))
    tau = np.clip(tau, tmin, tmax)
    resid = _residual(A, w, tau)
    ok = bool(success) and resid <= FEASIBILITY_TOL_N and inside
    obj = 0.5 * float(np.dot(tau - ref, tau - ref))
    return TensionResult("feasible" if ok else "infeasible", tau, obj, resid, code, message)


def qpa(A: np.ndarray, w: np.ndarray, tmin: np.ndarray, tmax: np.ndarray,
        tref=None, ftol: float = 1e-12, maxiter: int = 500) -> TensionResult:
    """QPA: ``min ½‖τ − τ_ref‖²`` s.t. ``A τ = −w``, ``τ_min ≤ τ ≤ τ_max``.

    Written as a user would: ``scipy.optimize.minimize(method="SLSQP")`` with the analytic
    gradient, the linear equality constraint with its Jacobian, the bounds, and a tight
    ``ftol``. ``tref`` is ``None``/``"min"`` (τ_min, the default), ``"mid"`` or a vector.

    ``ftol`` is SLSQP's *absolute* accuracy goal on the objective (here ~1e4 N²): 1e-12 is
    as tight as it can go; 1e-14 is unreachable and ends every solve at ``maxiter``
    (status 9). The start point is ``τ_ref`` clipped to the bounds, as a user would write
    it; SLSQP then needs ~2 iterations on tho8. (Starting from the projection of ``τ_ref``
    onto ``A τ = −w`` saves an iteration but costs a pseudo-inverse: measured slower.)
    """
    ref = _reference(tmin, tmax, tref)
    res = minimize(
        lambda t: 0.5 * float(np.dot(t - ref, t - ref)),
        np.clip(ref, tmin, tmax),
        jac=lambda t: t - ref,
        method="SLSQP",
        bounds=Bounds(tmin, tmax),
        constraints=[{"type": "eq", "fun": lambda t: A @ t + w, "jac": lambda t: A}],
        options={"ftol": ftol, "maxiter": maxiter},
    )
    return _qpa_result(A, w, tmin, tmax, ref, res.x, res.success, int(res.status),
                       str(res.message))


def qpa_trust_constr(A, w, tmin, tmax, tref=None, tol: float = 1e-12) -> TensionResult:
    """The same QP with ``scipy.optimize.minimize(method="trust-constr")`` (a second,
    independent solver, used to cross-check :func:`qpa`)."""
    ref = _reference(tmin, tmax, tref)
    m = A.shape[1]
    res = minimize(
        lambda t: 0.5 * float(np.dot(t - ref, t - ref)),
        _qpa_start(A, w, tmin, tmax, ref),
        jac=lambda t: t - ref,
        hess=lambda t: np.eye(m),
        method="trust-constr",
        bounds=Bounds(tmin, tmax),
        constraints=[LinearConstraint(A, -w, -w)],
        options={"gtol": tol, "xtol": tol, "maxiter": 20000},
    )
    return _qpa_result(A, w, tmin, tmax, ref, res.x, res.success, int(res.status),
                       str(res.message))


def qp_kkt_check(A, w, tmin, tmax, tau, tref=None, active_tol: float = 1e-6):
    """Exact optimality check of a QPA solution.

    Takes the active set of ``tau`` (cables within ``active_tol`` N of a bound), solves the
    equality-constrained QP on the free cables exactly (linear algebra), and checks the
    multiplier signs. Returns ``(exact_tau, kkt_ok)``: if ``kkt_ok``, ``exact_tau`` is the
    exact optimum for that active set.
    """
    ref = _reference(tmin, tmax, tref)
    lower = np.abs(tau - tmin) <= active_tol
    upper = np.abs(tau - tmax) <= active_tol
    free = ~(lower | upper)
    exact = np.where(lower, tmin, np.where(upper, tmax, 0.0)).astype(float)
    Af = A[:, free]
    rhs = -w - A[:, ~free] @ exact[~free]
    # τ_F = ref_F + A_Fᵀ λ with A_F τ_F = rhs  ⇒  (A_F A_Fᵀ) λ = rhs − A_F ref_F
    lam = np.linalg.lstsq(Af @ Af.T, rhs - Af @ ref[free], rcond=None)[0]
    exact[free] = ref[free] + Af.T @ lam
    mu = (exact - ref) - A.T @ lam  # bound multipliers: ≥ 0 at lower, ≤ 0 at upper
    ok = (bool(np.all(mu[lower] >= -1e-7)) and bool(np.all(mu[upper] <= 1e-7))
          and bool(np.all(exact[free] >= tmin[free] - 1e-9))
          and bool(np.all(exact[free] <= tmax[free] + 1e-9))
          and _residual(A, w, exact) <= 1e-8)
    return exact, ok


# ----------------------------------------------------------------------------------------
# Catenary (SPEC §1 cable plane, §3.3, thesis eq. 4.38) — TRDA with fsolve
# ----------------------------------------------------------------------------------------


def cable_plane(anchor: np.ndarray, point: np.ndarray):
    """Local coordinates of the platform point in the cable plane (SPEC §1).

    Returns ``(x_m, z_m, xhat)``: the horizontal distance ``x_m ≥ 0`` and height ``z_m`` of
    ``point`` relative to ``anchor``, and the horizontal unit vector ``xhat`` from the anchor
    towards the point (``(1, 0, 0)`` for a vertical cable, where it is arbitrary).
    """
    d = point - anchor
    x_m = math.hypot(d[0], d[1])
    xhat = np.array([d[0] / x_m, d[1] / x_m, 0.0]) if x_m > 0.0 else np.array([1.0, 0.0, 0.0])
    return x_m, float(d[2]), xhat


def _k_over_w(H, V, L, w, t1, t2):
    """``N/w`` with ``N = V·T2 − (V − wL)·T1``, computed without cancellation.

    ``N`` drives ``asinh(V/H) − asinh((V − wL)/H) = asinh(N / (H|H|))`` and the bracket
    ``(V − wL)/T2 − V/T1 = −N/(T1 T2)``. When ``V`` and ``V − wL`` have the same sign, the
    direct difference cancels as ``w → 0``; there
    ``N = H² wL (2V − wL) / (V T2 + (V − wL) T1)`` is exact and stable.
    """
    p = V - w * L
    if V * p > 0.0:
        return H * H * L * (2.0 * V - w * L) / (V * t2 + p * t1)
    return (V * t2 - p * t1) / w


def catenary_endpoint(H: float, V: float, L: float, w: float):
    """Forward map of the inextensible catenary (thesis eq. 4.38 without ``x_m, z_m``):
    the platform end relative to the anchor, ``(x, z)``, of a cable of arc length ``L``
    whose platform-end tension components are ``(H, V)``."""
    t1 = math.hypot(H, V)
    t2 = math.hypot(H, V - w * L)
    z = L * (2.0 * V - w * L) / (t1 + t2)
    if H == 0.0:
        return 0.0, z
    k = _k_over_w(H, V, L, w, t1, t2)
    return abs(H) * math.asinh(w * k / (H * abs(H))) / w, z


def catenary_residual(X, tau: float, x_m: float, z_m: float, w: float):
    """Thesis eq. 4.38, ``F(X)`` for ``X = [H, V, L]`` (m, m, N).

    ``F1 = |H|/w·[asinh(V/H) − asinh((V − wL)/H)] − x_m``,
    ``F2 = 1/w·[√(H²+V²) − √(H²+(V − wL)²)] − z_m``, ``F3 = √(H²+V²) − τ``,
    evaluated in algebraically identical forms that do not cancel as ``w·L/τ → 0``
    (``T1 − T2 = wL(2V − wL)/(T1 + T2)``; see :func:`_k_over_w`).
    """
    H, V, L = float(X[0]), float(X[1]), float(X[2])
    t1 = math.hypot(H, V)
    t2 = math.hypot(H, V - w * L)
    f2 = L * (2.0 * V - w * L) / (t1 + t2) - z_m
    if H == 0.0:
        f1 = -x_m
    else:
        k = _k_over_w(H, V, L, w, t1, t2)
        f1 = abs(H) * math.asinh(w * k / (H * abs(H))) / w - x_m
    return [f1, f2, t1 - tau]


def catenary_jacobian(X, tau: float, x_m: float, z_m: float, w: float):
    """Analytic Jacobian ``∂F/∂[H, V, L]`` of :func:`catenary_residual` (rows F1, F2, F3)."""
    H, V, L = float(X[0]), float(X[1]), float(X[2])
    p = V - w * L
    t1 = math.hypot(H, V)
    t2 = math.hypot(H, p)
    k = _k_over_w(H, V, L, w, t1, t2)
    t12 = t1 * t2
    # ∂F1/∂V = ∂F2/∂H = H/w·(1/T1 − 1/T2) = −H L (2V − wL) / (T1 T2 (T1 + T2))
    cross = -H * L * (2.0 * V - w * L) / (t12 * (t1 + t2))
    if H == 0.0:
        df1_dh = 0.0
    else:
        sgn = 1.0 if H > 0.0 else -1.0
        df1_dh = sgn * math.asinh(w * k / (H * abs(H))) / w - k / t12
    return [
        [df1_dh, cross, H / t2],
        [cross, k / t12, p / t2],
        [H / t1, V / t1, 0.0],
    ]


@dataclass
class CatenaryResult:
    """A solved catenary (one cable, platform-end tension given)."""

    H: float  #: horizontal tension component at the platform end, N
    V: float  #: vertical component at the platform end (tangent pointing away from anchor), N
    length_m: float  #: arc length L (= unstrained length: the cable is inextensible)
    chord_m: float
    residual: float  #: max(|F1|, |F2|) in m and |F3| in N, whichever is larger
    ier: int  #: MINPACK's flag (1 = converged; 0 for the closed-form vertical/w = 0 cases)
    nfev: int

    @property
    def sag_correction_m(self) -> float:
        return self.length_m - self.chord_m


def catenary_guess(tau: float, x_m: float, z_m: float, w: float):
    """Physical initial guess: the chord direction, tilted up by half the cable weight
    (the mean slope of a parabola equals the chord slope), rescaled to ``|(H, V)| = τ``."""
    c = math.hypot(x_m, z_m)
    h = tau * x_m / c
    v = tau * z_m / c + 0.5 * w * c
    s = tau / math.hypot(h, v)
    return [h * s, v * s, c]


def solve_catenary(tau: float, x_m: float, z_m: float, w: float,
                   xtol: float = 1e-13) -> CatenaryResult:
    """TRDA: solves thesis eq. 4.38 for ``[H, V, L]`` with ``scipy.optimize.fsolve``
    (MINPACK ``hybrj``: Powell's hybrid trust-region dogleg) and the analytic Jacobian.

    Closed forms for the two cases where the system degenerates: ``w = 0`` (a straight
    cable) and a vertical cable (``x_m ≈ 0``: ``H = 0``, ``V = ±τ``, ``L`` = chord).
    """
    c = math.hypot(x_m, z_m)
    if w == 0.0 or x_m <= 1e-12 * c:
        return CatenaryResult(tau * x_m / c, tau * z_m / c, c, c, 0.0, 0, 0)
    x0 = catenary_guess(tau, x_m, z_m, w)
    args = (tau, x_m, z_m, w)
    sol, info, ier, _msg = fsolve(catenary_residual, x0, args=args, fprime=catenary_jacobian,
                                  full_output=True, xtol=xtol)
    f = info["fvec"]
    return CatenaryResult(float(sol[0]), float(sol[1]), float(sol[2]), c,
                          float(np.max(np.abs(f))), int(ier), int(info["nfev"]))


def catenary_max_deflection(H: float, V: float, L: float, w: float, x_m: float, z_m: float):
    """Largest distance between the catenary and its chord: at the point where the tangent
    is parallel to the chord, ``V(s*) = H z_m / x_m``, ``s* = L − (V − V(s*))/w``."""
    if x_m <= 0.0 or w == 0.0 or H == 0.0:
        return 0.0
    vstar = H * z_m / x_m
    s = min(max(L - (V - vstar) / w, 0.0), L)
    xs, zs = catenary_endpoint(H, vstar, s, w)
    return abs(xs * z_m - zs * x_m) / math.hypot(x_m, z_m)


# ----------------------------------------------------------------------------------------
# Decoupled sag IK (SPEC §3.4)
# ----------------------------------------------------------------------------------------

TENSION_METHODS: dict = {"dsa": dsa, "qpa": qpa}


def catenary_force(result: CatenaryResult, xhat: np.ndarray) -> np.ndarray:
    """Force of the cable on the platform, in B: ``−(H x̂ + V ẑ)``."""
    return np.array([-result.H * xhat[0], -result.H * xhat[1], -result.V])


def sag_ik(robot: Robot, pose: Sequence[float], tension: str = "dsa") -> dict:
    """Decoupled sag inverse kinematics of one pose (thesis §4.3): straight IK → ``A`` →
    tension distribution → per cable, the catenary with ``τ_i`` at the platform end →
    ``length_m`` = arc length.

    Returns a dict shaped like one JSON line of ``cdpr ik --cable catenary``.
    """
    ik = straight_ik(robot, pose)
    w = gravity_wrench(robot, ik.rotation)
    sol = TENSION_METHODS[tension](ik.structure, w, robot.tension_min_n, robot.tension_max_n)
    report = {"pose": [float(v) for v in pose], "status": "ok", "tension_method": tension,
              "cable_model": "catenary"}
    if sol.status != "feasible":
        report["status"] = "infeasible"
        report["message"] = f"tension distribution: {sol.message}"
        report["equilibrium_residual"] = None
        report["cables"] = [{"index": i, "chord_m": float(c)} for i, c in enumerate(ik.chord_m)]
        return report
    cables = []
    forces = np.empty((robot.cable_count, 3))
    worst = 0.0
    for i in range(robot.cable_count):
        wi = float(robot.weight_n_per_m[i])
        tau = float(sol.tensions_n[i])
        x_m, z_m, xhat = cable_plane(robot.anchors[i], ik.platform_points[i])
        cat = solve_catenary(tau, x_m, z_m, wi)
        worst = max(worst, cat.residual)
        forces[i] = catenary_force(cat, xhat)
        cables.append({
            "index": i,
            "chord_m": cat.chord_m,
            "length_m": cat.length_m,
            "arc_length_m": cat.length_m,
            "sag_correction_m": cat.sag_correction_m,
            "elongation_m": 0.0,
            "max_deflection_m": catenary_max_deflection(cat.H, cat.V, cat.length_m, wi,
                                                        x_m, z_m),
            "tension_n": tau,
            "tension_anchor_n": math.hypot(cat.H, cat.V - wi * cat.length_m),
            "H_n": cat.H,
            "V_n": cat.V,
        })
    wrench = np.concatenate((forces.sum(axis=0), np.cross(ik.rb, forces).sum(axis=0)))
    # The residual the decoupled method leaves: catenary end forces are not along u_i.
    report["equilibrium_residual"] = float(np.linalg.norm(wrench[list(robot.rows)] + w))
    report["catenary_residual"] = worst
    report["cables"] = cables
    return report


# ----------------------------------------------------------------------------------------
# ANFIS evaluation and the ICSPA sag surrogate (SPEC §3.6)
# ----------------------------------------------------------------------------------------

#: ``format`` of a model JSON of the Rust ``anfis`` crate (``crates/anfis/src/io.rs``).
ANFIS_FORMAT = "anfis-takagi-sugeno"
#: ``format`` of a ``cdpr`` sag-surrogate file (``models/*.json``).
SURROGATE_FORMAT = "cdpr-sag-surrogate"
#: Relative tolerance of the ICSPA domain bounds (as in the Rust model).
ICSPA_DOMAIN_TOL = 1e-9
#: Density factor of the steel law ``ρ_L = 4000 d²`` that the ICSPA domain is stated in.
STEEL_DENSITY_FACTOR = MATERIALS["steel"]["density_factor"]


class AnfisModel:
    """First-order Takagi–Sugeno ANFIS (Jang's five layers), evaluated with numpy.

    Two JSON layouts are read:

    * the file of the Rust ``anfis`` crate (``"format": "anfis-takagi-sugeno"``,
      ``"version": 1``), e.g. ``models[0]`` of ``models/icspa.json``::

        {"inputs": [{"name": .., "unit": .., "min": .., "max": ..}, ...], "output": {...},
         "normalization": "min_max" | "z_score" | "none",
         "input_scalers": [{"offset": o, "scale": s}, ...], "output_scaler": {...},
         "layout": {"grid": {"mfs_per_input": [5, 5]}} | {"clustered": {"clusters": k}},
         "membership": [[{"type": "generalized_bell", "a": .., "b": .., "c": ..} |
                         {"type": "gaussian", "c": .., "sigma": ..}, ...], ...],
         "consequents": [[p_1, ..., p_n, q], ...],     # one row per rule
         "training": {...}}                            # not needed to evaluate

    * a hand-written layout (for quick experiments)::

        {"inputs": [{"name": "chord_m", ["min": 0.5, "max": 20.0]}, ...],
         ["normalize": true],              # inputs mapped to [0, 1] by min/max first
         "membership": [[{"type": "gbell", ...} | {"type": "gaussian", ...}, ...], ...]
           (or "mfs"; or inside each input as "mfs"),
         ["rules": [[i0, i1, ...], ...]],  # MF index per input; default: full grid
         "consequents": [[p_0, ..., p_{n-1}, r], ...]
           (or each rule as {"mf": [...], "consequent": [...]}),
         ["output_scale": s, "output_offset": o]}

    Evaluation, both layouts: ``z = (x − offset) / scale`` per input (the input scalers, or
    min/max with ``normalize``); memberships of ``z`` (bell ``1 / (1 + |(z − c)/a|^{2b})``,
    with ``|u|^{2b}`` as ``exp(b ln u²)``; Gaussian ``exp(−(z − c)² / 2σ²)``); firing
    strength ``w_r`` = product of rule ``r``'s memberships; ``ŷ = Σ w_r (p_r·z + q_r) / Σ
    w_r`` (equal weights if ``Σ w_r`` is 0 or not finite); output ``ŷ · scale + offset`` of
    the output scaler. Grid rules are every combination of one function per input, the last
    input varying fastest; clustered rule ``r`` uses function ``r`` of every input. A row
    with a non-finite input gives NaN. A JSON that does not fit raises ``ValueError``.
    """

    def __init__(self, spec: dict):
        if not isinstance(spec, dict):
            raise ValueError("ANFIS JSON: not an object")
        self.output_name: Optional[str] = None
        if "format" in spec:
            if spec["format"] != ANFIS_FORMAT:
                raise ValueError(f"ANFIS JSON: format {spec['format']!r} is not "
                                 f"{ANFIS_FORMAT!r}")
            self._read_crate_layout(spec)
        else:
            self._read_hand_layout(spec)
        self._prepare()

    # -- reading

    @staticmethod
    def _membership(mf: dict) -> tuple:
        """``(kind, width, b, c)``: kind 0 = bell (width ``a``), 1 = Gaussian (``σ``)."""
        kind = str(mf.get("type", mf.get("kind", "gbell"))).lower()
        if kind in ("generalized_bell", "gbell", "bell"):
            p = (0, float(mf["a"]), float(mf["b"]), float(mf["c"]))
            ok = p[1] > 0 and p[2] > 0
        elif kind in ("gaussian", "gauss"):
            p = (1, float(mf.get("sigma", mf.get("s"))), 0.0, float(mf["c"]))
            ok = p[1] > 0
        else:
            raise ValueError(f"ANFIS JSON: unknown membership type {kind!r}")
        if not (ok and all(math.isfinite(v) for v in p[1:])):
            raise ValueError(f"ANFIS JSON: invalid membership function {mf}")
        return p

    def _read_crate_layout(self, spec: dict) -> None:
        if spec.get("version") != 1:
            raise ValueError(f"ANFIS JSON: unsupported version {spec.get('version')!r}")
        inputs = spec["inputs"]
        n = len(inputs)
        self.names = [str(v["name"]) for v in inputs]
        self.output_name = str(spec["output"]["name"])
        scalers, membership = spec["input_scalers"], spec["membership"]
        if n == 0 or len(scalers) != n or len(membership) != n:
            raise ValueError("ANFIS JSON: inputs, input_scalers and membership differ in "
                             "length")
        self.offset = np.array([float(s["offset"]) for s in scalers])
        self.scale = np.array([float(s["scale"]) for s in scalers])
        out = spec["output_scaler"]
        self.out_offset, self.out_scale = float(out["offset"]), float(out["scale"])
        self.mfs = [[self._membership(mf) for mf in per] for per in membership]
        counts = [len(m) for m in self.mfs]
        layout = spec["layout"]
        if "grid" in layout:
            if list(layout["grid"]["mfs_per_input"]) != counts:
                raise ValueError("ANFIS JSON: grid counts differ from the membership lists")
            self.rule_mf = np.indices(counts).reshape(n, -1).T
        elif "clustered" in layout:
            k = int(layout["clustered"]["clusters"])
            if k == 0 or any(c != k for c in counts):
                raise ValueError("ANFIS JSON: a clustered model needs one function per "
                                 "cluster on every input")
            self.rule_mf = np.repeat(np.arange(k)[:, None], n, axis=1)
        else:
            raise ValueError(f"ANFIS JSON: unknown layout {sorted(layout)}")
        self.consequents = np.asarray(spec["consequents"], dtype=float)

    def _read_hand_layout(self, spec: dict) -> None:
        inputs = spec.get("inputs")
        if not inputs:
            raise ValueError("ANFIS JSON: no `inputs`")
        self.names = [i["name"] if isinstance(i, dict) else str(i) for i in inputs]
        n = len(self.names)
        mfs = spec.get("membership") or spec.get("mfs") or [i.get("mfs") for i in inputs]
        if mfs is None or len(mfs) != n or any(m is None for m in mfs):
            raise ValueError("ANFIS JSON: need one membership list per input")
        self.mfs = [[self._membership(mf) for mf in per] for per in mfs]
        if spec.get("normalize", False):
            lo = np.array([float(i["min"]) for i in inputs])
            self.offset, self.scale = lo, np.array([float(i["max"]) for i in inputs]) - lo
        else:
            self.offset, self.scale = np.zeros(n), np.ones(n)
        self.out_offset = float(spec.get("output_offset", 0.0))
        self.out_scale = float(spec.get("output_scale", 1.0))
        rules = spec.get("rules")
        if rules and isinstance(rules[0], dict):
            idx = [r["mf"] for r in rules]
            cons = [r["consequent"] for r in rules]
        else:
            cons = spec.get("consequents")
            idx = rules if rules else np.indices([len(m) for m in mfs]).reshape(n, -1).T
        self.rule_mf = np.asarray(idx, dtype=int)
        self.consequents = np.asarray(cons, dtype=float)

    def _prepare(self) -> None:
        """Checks the pieces and lays the parameters out as arrays for :meth:`evaluate`."""
        n, counts = len(self.names), [len(m) for m in self.mfs]
        rules = len(self.rule_mf)
        if self.consequents.shape != (rules, n + 1):
            raise ValueError(f"ANFIS JSON: consequents must be {rules} × {n + 1}")
        if self.rule_mf.shape != (rules, n) or np.any(self.rule_mf < 0) \
                or np.any(self.rule_mf >= np.asarray(counts)):
            raise ValueError("ANFIS JSON: a rule names a membership function that is not "
                             "there")
        scalers = np.concatenate((self.offset, self.scale, [self.out_offset, self.out_scale]))
        if not (np.all(np.isfinite(scalers)) and np.all(self.scale != 0)
                and self.out_scale != 0 and np.all(np.isfinite(self.consequents))):
            raise ValueError("ANFIS JSON: non-finite or zero scaler, or non-finite "
                             "consequent")
        # Memberships as (input, function) arrays, padded to the longest list with unused
        # unit bells (no rule refers to them).
        k = max(counts)
        kind, width, b, c = (np.zeros((n, k)), np.ones((n, k)), np.ones((n, k)),
                             np.zeros((n, k)))
        for i, per in enumerate(self.mfs):
            for j, mf in enumerate(per):
                kind[i, j], width[i, j], b[i, j], c[i, j] = mf
        self._width, self._b, self._c = width, b, c
        self._gauss = kind == 1
        self._any_gauss = bool(self._gauss.any())
        # Column of each rule's function in the flattened (input × function) memberships.
        self._gather = [i * k + self.rule_mf[:, i] for i in range(n)]
        self._p = np.ascontiguousarray(self.consequents[:, :n].T)
        self._q = self.consequents[:, n].copy()

    @classmethod
    def load(cls, path) -> "AnfisModel":
        with open(path) as f:
            return cls(json.load(f))

    # -- evaluation

    def evaluate(self, X: np.ndarray) -> np.ndarray:
        """Outputs for the rows of ``X`` (n_samples × n_inputs, columns in ``self.names``)."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        if X.shape[1] != len(self.names):
            raise ValueError(f"ANFIS input has {X.shape[1]} columns, model has "
                             f"{len(self.names)} inputs")
        Z = (X - self.offset) / self.scale
        u = (Z[:, :, None] - self._c) / self._width
        u2 = u * u
        with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
            mu = 1.0 / (1.0 + np.exp(self._b * np.log(u2)))
            if self._any_gauss:
                mu = np.where(self._gauss, np.exp(-0.5 * u2), mu)
            mu = mu.reshape(len(Z), -1)
            w = mu[:, self._gather[0]]
            for g in self._gather[1:]:
                w *= mu[:, g]
            total = w.sum(axis=1)
            f = Z @ self._p + self._q
            y = (w * f).sum(axis=1) / total
            flat = ~((total > 0.0) & np.isfinite(total))
            if flat.any():  # every strength underflowed: equal weights
                y[flat] = f[flat].mean(axis=1)
            y = y * self.out_scale + self.out_offset
        y[~np.all(np.isfinite(X), axis=1)] = np.nan
        return y


def _within(v, lo: float, hi: float):
    tol = ICSPA_DOMAIN_TOL * max(abs(lo), abs(hi), 1e-300)
    return (v >= lo - tol) & (v <= hi + tol)


class IcspaModel:
    """ICSPA sag surrogate from a ``cdpr`` model file (``models/icspa.json``,
    ``models/icspa-scaled.json``: ``"format": "cdpr-sag-surrogate"``, ``"version": 1``,
    ``"kind": "icspa" | "icspa-scaled"``), predicting what ``cdpr ik --cable icspa:FILE``
    predicts per cable (``IcspaModel::predict_weight`` in
    ``crates/cdpr/src/surrogate/icspa.rs``):

    * the model file's ANFIS (``models[0]``, inputs ``lambda``, ``slope``) sees
      ``λ = w·L_s/τ`` and ``s = z_m/L_s``;
    * its output ``ŷ`` is ``ΔL/L_s`` (``icspa``, output ``sag_over_chord``) or
      ``ΔL/ΔL_par`` (``icspa-scaled``, ``sag_over_parabolic_sag``) with
      ``ΔL_par = L_s λ² cos²θ / 24``, ``cos θ = x_m/L_s``;
    * the sag correction is ``ΔL = ŷ · L_s`` (or ``ŷ · ΔL_par``), m, floored at 0 (NaN stays
      NaN);
    * ``in_domain`` tests the file's ``icspa.domain`` (chord, ``z_m/L_s``, τ, diameter
      ranges, ``λ ≤ λ_max``; relative tolerance 1e-9) with the steel-equivalent diameter
      ``d = √(w / (4000 g))``, g = 9.81 (only ``w`` matters to the catenary).

    Per-cable inputs, as the IK pipeline feeds them (``crates/cdpr/src/ik.rs``): the
    straight chord ``L_s``, the cable-plane coordinates ``x_m`` (horizontal, ≥ 0) and
    ``z_m`` (height of the platform point above the anchor), the platform-end tension ``τ``
    of the tension distribution and the weight per metre ``w``. CSPA files (kind ``cspa``)
    are pose models, not per-cable ones, and are refused with ``ValueError``.
    """

    #: Columns of :meth:`evaluate`'s input, as :func:`icspa_inputs` builds them.
    names = ("chord_m", "horizontal_m", "vertical_m", "tension_n", "weight_n_per_m")
    #: ANFIS output name per kind.
    TARGETS = {"icspa": "sag_over_chord", "icspa-scaled": "sag_over_parabolic_sag"}

    def __init__(self, spec: dict):
        if spec.get("format") != SURROGATE_FORMAT:
            raise ValueError(f"surrogate JSON: format {spec.get('format')!r} is not "
                             f"{SURROGATE_FORMAT!r}")
        if spec.get("version") != 1:
            raise ValueError(f"surrogate JSON: unsupported version {spec.get('version')!r}")
        if spec.get("ground_truth") != "catenary":
            raise ValueError(f"surrogate JSON: unsupported ground truth "
                             f"{spec.get('ground_truth')!r}")
        self.kind = spec.get("kind")
        if self.kind not in self.TARGETS:
            raise ValueError(f"surrogate JSON: kind {self.kind!r} is not a per-cable ICSPA "
                             f"({', '.join(self.TARGETS)})")
        models = spec.get("models") or []
        if len(models) != 1:
            raise ValueError(f"surrogate JSON: ICSPA needs exactly 1 model, found "
                             f"{len(models)}")
        self.anfis = AnfisModel(models[0])
        if self.anfis.names != ["lambda", "slope"]:
            raise ValueError(f"surrogate JSON: ICSPA needs ANFIS inputs ['lambda', 'slope'], "
                             f"found {self.anfis.names}")
        if self.anfis.output_name != self.TARGETS[self.kind]:
            raise ValueError(f"surrogate JSON: {self.kind} needs ANFIS output "
                             f"{self.TARGETS[self.kind]!r}, found {self.anfis.output_name!r}")
        d = spec["icspa"]["domain"]
        self.domain = {k: (float(d[k][0]), float(d[k][1]))
                       for k in ("chord_m", "slope", "tension_n", "diameter_m")}
        self.lambda_max = float(d["lambda_max"])

    @classmethod
    def load(cls, path) -> "IcspaModel":
        with open(path) as f:
            return cls(json.load(f))

    def predict(self, chord_m, horizontal_m, vertical_m, tension_n, weight_n_per_m):
        """``(sag_correction_m, in_domain)`` per cable (arrays, broadcast together)."""
        chord, horizontal, vertical, tau, w = (
            np.asarray(v, dtype=float) for v in (chord_m, horizontal_m, vertical_m, tension_n,
                                                 weight_n_per_m))
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            lam = w * chord / tau
            slope = vertical / chord
            if lam.shape != slope.shape:
                lam, slope = np.broadcast_arrays(lam, slope)
            y = self.anfis.evaluate(np.column_stack((lam.ravel(), slope.ravel())))
            y = y.reshape(lam.shape)
            if self.kind == "icspa":
                scale = chord
            else:
                cos = horizontal / chord
                scale = chord * lam * lam * cos * cos / 24.0
            sag = y * scale
            sag = np.where(sag < 0.0, 0.0, sag)
            # Domain, stated for steel: the steel diameter of the same w.
            d = np.sqrt(w / (STEEL_DENSITY_FACTOR * STANDARD_GRAVITY))
            lam_steel = STEEL_DENSITY_FACTOR * d * d * STANDARD_GRAVITY * chord / tau
            dom = self.domain
            inside = (np.isfinite(chord) & np.isfinite(vertical) & np.isfinite(tau)
                      & np.isfinite(d) & (chord > 0.0) & (tau > 0.0)
                      & _within(chord, *dom["chord_m"]) & _within(slope, *dom["slope"])
                      & _within(tau, *dom["tension_n"]) & _within(d, *dom["diameter_m"])
                      & (lam_steel <= self.lambda_max * (1.0 + ICSPA_DOMAIN_TOL)))
        return sag, inside

    def evaluate(self, X: np.ndarray) -> np.ndarray:
        """Sag corrections (m) for the rows of ``X`` (columns in ``self.names``, as built by
        :func:`icspa_inputs`); the domain flag is computed too (as the Rust call does)."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        return self.predict(*X.T)[0]


def load_model(path):
    """An :class:`IcspaModel` for a ``cdpr`` surrogate file, else an :class:`AnfisModel`."""
    with open(path) as f:
        spec = json.load(f)
    if isinstance(spec, dict) and spec.get("format") == SURROGATE_FORMAT:
        return IcspaModel(spec)
    return AnfisModel(spec)


def icspa_inputs(robot: Robot, ik: StraightIk, tensions: np.ndarray, names) -> np.ndarray:
    """Per-cable model inputs for one pose, by name: ``chord_m`` (straight chord),
    ``vertical_m`` (= z_m), ``horizontal_m`` (= x_m), ``tension_n`` (the distribution's
    tensions), ``diameter_m``, ``weight_n_per_m`` (w)."""
    d = ik.platform_points - robot.anchors
    cols = {
        "chord_m": ik.chord_m,
        "vertical_m": d[:, 2],
        "horizontal_m": np.hypot(d[:, 0], d[:, 1]),
        "tension_n": np.asarray(tensions, dtype=float),
        "diameter_m": robot.diameter_m,
        "weight_n_per_m": robot.weight_n_per_m,
    }
    missing = [n for n in names if n not in cols]
    if missing:
        raise ValueError(f"ANFIS inputs not available per cable: {missing}")
    return np.column_stack([cols[n] for n in names])


def icspa_agreement(robot: Robot, model: IcspaModel, rust_rows: Sequence[dict]) -> dict:
    """Compares :class:`IcspaModel` with ``cdpr ik ROBOT --cable icspa:FILE`` JSON lines
    (``rust_rows``, one per pose): for every ``ok`` row, the Python prediction from this
    module's straight IK and cable plane with the row's own ``tension_n`` (so that a tied LP
    optimum cannot make the tension distributions differ) against its ``sag_correction_m``.
    Returns the largest ``|Δ|`` (m), the number of cables compared, and how many poses'
    ``in_domain`` flags differ."""
    worst, cables, flags = 0.0, 0, 0
    for row in rust_rows:
        if row.get("status") != "ok":
            continue
        ik = straight_ik(robot, row["pose"])
        tau = np.array([c["tension_n"] for c in row["cables"]])
        rust = np.array([c["sag_correction_m"] for c in row["cables"]])
        sag, inside = model.predict(*icspa_inputs(robot, ik, tau, model.names).T)
        worst = max(worst, float(np.max(np.abs(sag - rust))))
        cables += len(rust)
        flags += bool(inside.all()) != row.get("in_domain")
    return {"max_abs_diff_m": worst, "cables": cables, "in_domain_mismatch": flags}


# ----------------------------------------------------------------------------------------
# Command line
# ----------------------------------------------------------------------------------------


def read_poses(path) -> np.ndarray:
    """Poses from a CSV file with header ``x,y,z,rx,ry,rz``."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = [h.strip() for h in next(reader)]
        if header != ["x", "y", "z", "rx", "ry", "rz"]:
            raise ValueError(f"{path}: header must be x,y,z,rx,ry,rz, got {','.join(header)}")
        rows = [[float(v) for v in row] for row in reader if row]
    return np.asarray(rows, dtype=float).reshape(-1, 6)


def environment() -> dict:
    """What the numbers were measured with."""
    cpu = platform.processor()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next((ln.split(":", 1)[1].strip() for ln in f if ln.startswith("model name")),
                       cpu)
    except OSError:
        pass
    try:
        load = [round(v, 2) for v in os.getloadavg()]
    except OSError:
        load = None
    return {"python": platform.python_version(), "numpy": np.__version__,
            "scipy": scipy.__version__, "machine": platform.machine(), "cpu": cpu,
            "cores": os.cpu_count(), "load_average_1_5_15min": load,
            "os": platform.platform()}


def _time(fn: Callable, *args):
    """``(fn(*args), (wall seconds, this thread's CPU seconds))``."""
    c0 = time.thread_time()
    t0 = time.perf_counter()
    out = fn(*args)
    t1 = time.perf_counter()
    return out, (t1 - t0, time.thread_time() - c0)


def _summary(samples: list) -> Optional[dict]:
    """Wall-clock statistics (µs) over the poses, and the median CPU time of the thread
    (less sensitive to other processes on a shared machine)."""
    if not samples:
        return None
    us = sorted(s[0] * 1e6 for s in samples)
    return {"median_us": statistics.median(us), "p10_us": us[len(us) // 10],
            "p90_us": us[(9 * len(us)) // 10], "min_us": us[0],
            "cpu_median_us": statistics.median(s[1] * 1e6 for s in samples),
            "samples": len(us)}


def _per(sample, m):
    return (sample[0] / m, sample[1] / m)


def run_kernels(robot: Robot, poses: np.ndarray, model=None, warmup: int = 20) -> dict:
    """Times each kernel once per pose (``time.perf_counter``) after a warm-up pass; returns
    per-kernel medians (µs) over the poses. ``model`` (an :class:`IcspaModel` or an
    :class:`AnfisModel`, optional) is timed on the cables of each DSA-feasible pose with
    its DSA tensions, inputs built outside the timer."""
    m = robot.cable_count
    tmin, tmax = robot.tension_min_n, robot.tension_max_n
    times = {k: [] for k in ("straight_ik", "gravity_wrench", "dsa", "qpa", "trda_pose",
                             "trda_cable", "sag_ik_dsa_catenary", "icspa_cable")}
    counts = {"poses": len(poses), "dsa_feasible": 0, "qpa_feasible": 0,
              "max_dsa_residual_n": 0.0, "max_qpa_residual_n": 0.0,
              "max_trda_residual": 0.0, "max_sag_correction_m": 0.0}

    def one(pose, record: bool):
        ik, t = _time(straight_ik, robot, pose)
        w, tw = _time(gravity_wrench, robot, ik.rotation)
        d, td = _time(dsa, ik.structure, w, tmin, tmax)
        q, tq = _time(qpa, ik.structure, w, tmin, tmax)
        if record:
            times["straight_ik"].append(t)
            times["gravity_wrench"].append(tw)
            times["dsa"].append(td)
            times["qpa"].append(tq)
            if d.status == "feasible":
                counts["dsa_feasible"] += 1
                counts["max_dsa_residual_n"] = max(counts["max_dsa_residual_n"], d.residual_n)
            if q.status == "feasible":
                counts["qpa_feasible"] += 1
                counts["max_qpa_residual_n"] = max(counts["max_qpa_residual_n"], q.residual_n)
        if d.status != "feasible":
            return
        planes = [cable_plane(robot.anchors[i], ik.platform_points[i]) for i in range(m)]
        cats, tc = _time(lambda: [solve_catenary(float(d.tensions_n[i]), planes[i][0],
                                                 planes[i][1], float(robot.weight_n_per_m[i]))
                                  for i in range(m)])
        _, ts = _time(sag_ik, robot, pose, "dsa")
        if record:
            times["trda_pose"].append(tc)
            times["trda_cable"].append(_per(tc, m))
            times["sag_ik_dsa_catenary"].append(ts)
            counts["max_trda_residual"] = max([counts["max_trda_residual"]]
                                              + [c.residual for c in cats])
            counts["max_sag_correction_m"] = max([counts["max_sag_correction_m"]]
                                                 + [c.sag_correction_m for c in cats])
        if model is not None:
            X = icspa_inputs(robot, ik, d.tensions_n, model.names)
            sag, te = _time(model.evaluate, X)
            if record:
                times["icspa_cable"].append(_per(te, m))
                if isinstance(model, IcspaModel):
                    counts["max_icspa_sag_correction_m"] = max(
                        counts.get("max_icspa_sag_correction_m", 0.0), float(np.max(sag)))

    for pose in poses[:warmup]:
        one(pose, record=False)
    env_before = environment()
    for pose in poses:
        one(pose, record=True)
    kernels = {k: _summary(v) for k, v in times.items()}
    env_after = environment()
    if model is None:
        kernels["icspa_cable"] = "n/a"
    env_before["load_average_after"] = env_after["load_average_1_5_15min"]
    return {"robot": robot.name, "cables": m, "environment": env_before,
            "method": {"timer": "time.perf_counter (wall); time.thread_time (cpu_median_us)",
                       "statistic": "median over poses",
                       "warmup_poses": min(warmup, len(poses)),
                       "dsa": "scipy.optimize.linprog(method='highs-ds')",
                       "qpa": "scipy.optimize.minimize(method='SLSQP', ftol=1e-12), start = "
                              "tau_min",
                       "trda": "scipy.optimize.fsolve (MINPACK hybrj) + analytic Jacobian, "
                               "xtol=1e-13",
                       "trda_pose": "8 fsolve calls (all cables of a pose), DSA tensions",
                       "sag_ik_dsa_catenary": "straight IK + wrench + DSA + per-cable TRDA "
                                              "+ report, the `batch` work per pose",
                       "icspa_cable": _model_method(model)},
            "counts": counts, "kernels": kernels}


def _model_method(model) -> str:
    if model is None:
        return "n/a (no --model)"
    if isinstance(model, IcspaModel):
        return (f"IcspaModel.evaluate ({model.kind}): lambda = w L/tau, slope = z/L, numpy "
                f"ANFIS ({len(model.anfis.rule_mf)} rules), sag + in_domain, the m cables of "
                "a pose in one call, per cable = pose time / m")
    return ("AnfisModel.evaluate on the m cables of a pose in one call, per cable = pose "
            "time / m")


def _cmd_kernels(args) -> int:
    robot = load_robot(args.robot)
    poses = read_poses(args.poses)
    model = _load_model(args.model)
    result = run_kernels(robot, poses, model, warmup=args.warmup)
    text = json.dumps(result, indent=2)
    if args.out:
        Path(args.out).write_text(text + "\n")
    print(f"{robot.name}: {len(poses)} poses, SciPy {scipy.__version__}, "
          f"numpy {np.__version__}; median per pose:", file=sys.stderr)
    for name, s in result["kernels"].items():
        val = s if isinstance(s, str) else (f"{s['median_us']:10.1f} µs  "
                                            f"(cpu {s['cpu_median_us']:.1f} µs)")
        print(f"  {name:22s} {val}", file=sys.stderr)
    if not args.out:
        print(text)
    return 0


def _load_model(path):
    """:func:`load_model`, or ``None`` (reported on stderr) when ``path`` is empty or the
    file cannot be evaluated."""
    if not path:
        return None
    try:
        return load_model(path)
    except (OSError, ValueError, KeyError, TypeError, json.JSONDecodeError) as e:
        print(f"--model {path}: cannot evaluate ({e}); ICSPA timing reported as n/a",
              file=sys.stderr)
        return None


def _cmd_batch(args) -> int:
    robot = load_robot(args.robot)
    poses = read_poses(args.poses)
    out = open(args.out, "w") if args.out else sys.stdout
    ok = 0
    c0 = time.process_time()
    t0 = time.perf_counter()
    try:
        for pose in poses:
            report = sag_ik(robot, pose.tolist(), args.tension)
            ok += report["status"] == "ok"
            out.write(json.dumps(report) + "\n")
    finally:
        if out is not sys.stdout:
            out.close()
    total = time.perf_counter() - t0
    cpu = time.process_time() - c0
    n = max(len(poses), 1)
    summary = {"robot": robot.name, "poses": len(poses), "ok": ok,
               "tension_method": args.tension, "cable_model": "catenary",
               "total_s": total, "per_pose_us": total / n * 1e6,
               "cpu_s": cpu, "cpu_per_pose_us": cpu / n * 1e6}
    print(json.dumps(summary), file=sys.stderr)
    return 0


def _cmd_icspa_check(args) -> int:
    robot = load_robot(args.robot)
    model = IcspaModel.load(args.model)
    with open(args.rust) as f:
        rows = [json.loads(line) for line in f if line.strip()]
    result = icspa_agreement(robot, model, rows)
    result["poses"] = len(rows)
    result["tol_m"] = args.tol
    result["ok"] = (result["cables"] > 0 and result["max_abs_diff_m"] <= args.tol
                    and result["in_domain_mismatch"] == 0)
    print(json.dumps(result))
    return 0 if result["ok"] else 1


def _ea(robot_name_or_path, robot):
    """EA per cable (``E·π d²/4``) from the robot's material(s)."""
    from sag_reference import axial_stiffness_n
    if robot_name_or_path in BUILTIN_ROBOTS:
        spec = BUILTIN_ROBOTS[robot_name_or_path]
    else:
        import tomllib
        with open(robot_name_or_path, "rb") as f:
            spec = tomllib.load(f)
    cab = [{**spec.get("cable", {}), **c} for c in spec["cables"]]
    e = [float(c["youngs_modulus_pa"]) if "youngs_modulus_pa" in c
         else MATERIALS[c["material"]]["youngs_modulus_pa"] for c in cab]
    return axial_stiffness_n(robot, e)


def _run_rows(rows, solve, out_path, extra):
    """Solves each row, writes one JSON line per row, prints the timing summary."""
    out = open(out_path, "w") if out_path else sys.stdout
    ok, times = 0, []
    c0 = time.process_time()
    t0 = time.perf_counter()
    try:
        for row in rows:
            t = time.perf_counter()
            report = solve(row)
            times.append(time.perf_counter() - t)
            ok += report["status"] == "ok"
            out.write(json.dumps(report) + "\n")
    finally:
        if out is not sys.stdout:
            out.close()
    total, cpu, n = time.perf_counter() - t0, time.process_time() - c0, max(len(rows), 1)
    print(json.dumps({**extra, "poses": len(rows), "ok": ok, "total_s": total,
                      "per_pose_us": total / n * 1e6,
                      "median_us": statistics.median(times) * 1e6 if times else None,
                      "cpu_s": cpu, "cpu_per_pose_us": cpu / n * 1e6}), file=sys.stderr)
    return 0


def _cmd_coupled(args) -> int:
    from sag_reference import coupled_sag_ik
    robot = load_robot(args.robot)
    ea = _ea(args.robot, robot) if args.cable == "elastic-catenary" else None
    return _run_rows([p.tolist() for p in read_poses(args.poses)],
                     lambda pose: coupled_sag_ik(robot, pose, args.tension, ea), args.out,
                     {"robot": robot.name, "tension_method": args.tension,
                      "cable_model": args.cable, "coupling": "coupled"})


def _cmd_fk(args) -> int:
    from sag_reference import FK_PERTURBATION, sagging_fk
    robot = load_robot(args.robot)
    ea = _ea(args.robot, robot) if args.cable == "elastic-catenary" else None
    with open(args.lengths) as f:
        rows = [json.loads(line) for line in f if line.strip()]
    rows = [r for r in rows if r.get("status") == "ok"]

    def solve(r):
        start = np.asarray(r["pose"]) + np.asarray(FK_PERTURBATION)
        rep = sagging_fk(robot, [c["length_m"] for c in r["cables"]], start, ea)
        rep["ik_pose"] = r["pose"]
        rep["lengths_m"] = [c["length_m"] for c in r["cables"]]
        return rep

    return _run_rows(rows, solve, args.out, {"robot": robot.name, "cable_model": args.cable,
                                             "start": "IK pose + FK_PERTURBATION"})


def _pose_rows_args(p) -> None:
    """The options of the per-pose JSONL commands (`batch`, `coupled`)."""
    p.add_argument("--poses", required=True, help="CSV with header x,y,z,rx,ry,rz")
    p.add_argument("--robot", default="tho8", help="built-in name or robot .toml")
    p.add_argument("--out", help="JSONL output (default: stdout)")
    p.add_argument("--tension", default="dsa", choices=sorted(TENSION_METHODS))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    k = sub.add_parser("kernels", help="time each kernel per pose (medians)")
    k.add_argument("--poses", required=True, help="CSV with header x,y,z,rx,ry,rz")
    k.add_argument("--robot", default="tho8", help="built-in name or robot .toml")
    k.add_argument("--out", help="results JSON (default: stdout)")
    k.add_argument("--model", help="ICSPA model file (models/icspa.json) or ANFIS JSON to "
                                   "time the per-cable sag prediction (else n/a)")
    k.add_argument("--warmup", type=int, default=20, help="poses run before timing")
    k.set_defaults(func=_cmd_kernels)
    b = sub.add_parser("batch", help="decoupled sag IK (tension + catenary) per pose, JSONL")
    _pose_rows_args(b)
    b.set_defaults(func=_cmd_batch)
    cp = sub.add_parser("coupled", help="coupled sag IK (fixed point of the tension method "
                                         "on A_cat(τ), fsolve per cable) per pose, JSONL")
    _pose_rows_args(cp)
    cp.add_argument("--cable", default="catenary", choices=["catenary", "elastic-catenary"])
    cp.set_defaults(func=_cmd_coupled)
    fk = sub.add_parser("fk", help="sagging FK (fsolve on the platform equilibrium) for the "
                                   "lengths of each ok row of a `cdpr ik` JSONL, JSONL")
    fk.add_argument("--lengths", required=True, help="JSONL of `cdpr ik` (length_m, pose)")
    fk.add_argument("--robot", default="tho8", help="built-in name or robot .toml")
    fk.add_argument("--out", help="JSONL output (default: stdout)")
    fk.add_argument("--cable", default="elastic-catenary",
                    choices=["catenary", "elastic-catenary"])
    fk.set_defaults(func=_cmd_fk)
    c = sub.add_parser("icspa-check", help="ICSPA predictions against `cdpr ik --cable "
                                           "icspa:FILE --format jsonl` output")
    c.add_argument("--robot", default="tho8", help="built-in name or robot .toml")
    c.add_argument("--model", required=True, help="ICSPA model file (models/icspa.json)")
    c.add_argument("--rust", required=True, help="JSONL written by `cdpr ik`")
    c.add_argument("--tol", type=float, default=1e-12, help="largest |Δ| accepted, m")
    c.set_defaults(func=_cmd_icspa_check)
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (OSError, ValueError) as e:
        print(f"pipeline.py: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
